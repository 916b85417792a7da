// The generated micro_auv model instantiated for float (what examples/firmware runs on a
// Cortex-M4F) against the same model in double, over random states.
//
// Tolerance: normwise relative error ||x_float - x_double||_inf / ||x_double||_inf <= 2e-5 for
// M, H, S and qddot, with theta within ±1.2 rad (the Euler-angle rates are singular at ±pi/2;
// cos(1.2) = 0.36). Rounding the inputs and every one of forward_dynamics' 735 operations to
// float (unit roundoff u = 2^-24 = 6.0e-8) gives at most a few hundred u when errors add up
// without cancellation (735 u = 4.4e-5 worst case for a chain, far less for a balanced sum); the
// divisions by cos(theta) and by the mass-matrix factors amplify input errors by at most ~3 here.
// Measured worst case over 2000 states: printed by the test (2.2e-6, qddot); 2e-5 leaves margin
// for other compilers and libm, and stays ~1000x below what a controller notices (the ASMC
// tolerates ±15 % model error, spec §6).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <random>

#include "micro_auv/model.hpp"

namespace {

namespace auv = remora::micro_auv;

template <class A, class B>
double relative_error(const A& single, const B& reference) {
  const double scale = reference.cwiseAbs().maxCoeff();
  return (single.template cast<double>() - reference).cwiseAbs().maxCoeff() /
         std::max(scale, 1e-300);
}

constexpr double kTolerance = 2e-5;

TEST(FloatModel, MatchesDoubleToTheStatedTolerance) {
  const auv::PreparedParams<double> pd;
  const auv::PreparedParams<float> pf;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_M = 0, worst_H = 0, worst_S = 0, worst_qddot = 0;
  for (int k = 0; k < 2000; ++k) {
    auv::Vector6<double> q, qdot;
    auv::Vector3<double> vc;
    auv::ThrustVector<double> tau;
    for (int i = 0; i < 6; ++i) {
      q(i) = (i < 3 ? 10.0 : 1.2) * unit(rng);
      qdot(i) = unit(rng);
      tau(i) = 5.0 * unit(rng);
    }
    for (int i = 0; i < 3; ++i) vc(i) = 0.3 * unit(rng);
    // The same inputs for both: the double model gets the float-rounded values, so the error
    // measured is the float evaluation's alone.
    const auv::Vector6<float> qf = q.cast<float>(), qdotf = qdot.cast<float>();
    const auv::Vector3<float> vcf = vc.cast<float>();
    const auv::ThrustVector<float> tauf = tau.cast<float>();
    q = qf.cast<double>();
    qdot = qdotf.cast<double>();
    vc = vcf.cast<double>();
    tau = tauf.cast<double>();

    auv::Matrix6<double> M;
    auv::Vector6<double> H, qddot;
    auv::InputMatrix<double> S;
    auv::dynamics(pd, q, qdot, vc, &M, &H, &S);
    auv::forward_dynamics(pd, q, qdot, vc, tau, &qddot);
    auv::Matrix6<float> Mf;
    auv::Vector6<float> Hf, qddotf;
    auv::InputMatrix<float> Sf;
    auv::dynamics(pf, qf, qdotf, vcf, &Mf, &Hf, &Sf);
    auv::forward_dynamics(pf, qf, qdotf, vcf, tauf, &qddotf);

    worst_M = std::max(worst_M, relative_error(Mf, M));
    worst_H = std::max(worst_H, relative_error(Hf, H));
    worst_S = std::max(worst_S, relative_error(Sf, S));
    worst_qddot = std::max(worst_qddot, relative_error(qddotf, qddot));
  }
  std::printf("float vs double, worst normwise relative error over 2000 states: M %.2e, H %.2e, "
              "S %.2e, qddot %.2e (tolerance %.0e)\n",
              worst_M, worst_H, worst_S, worst_qddot, kTolerance);
  EXPECT_LE(worst_M, kTolerance);
  EXPECT_LE(worst_H, kTolerance);
  EXPECT_LE(worst_S, kTolerance);
  EXPECT_LE(worst_qddot, kTolerance);
}

}  // namespace
