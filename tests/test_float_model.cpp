// The generated micro_auv model instantiated for float (what examples/firmware runs on a
// Cortex-M4F) against the same model in double, over random states: every generated function
// (prepare, mass_matrix, bias_vector, input_matrix, dynamics, inverse_dynamics,
// forward_dynamics, kinetic_energy, potential_energy).
//
// Tolerance: normwise relative error ||x_float - x_double||_inf / ||x_double||_inf <= 2e-5 for
// M, H, S, qddot and tau_gen (T relative to T, V to |m g z| + 1 J), with theta within ±1.2 rad
// (the Euler-angle rates are singular at ±pi/2; cos(1.2) = 0.36); prepare's derived values enter
// every one of them. Rounding the inputs and every one of forward_dynamics' 735 operations to
// float (unit roundoff u = 2^-24 = 6.0e-8) gives at most a few hundred u when errors add up
// without cancellation (735 u = 4.4e-5 worst case for a chain, far less for a balanced sum); the
// divisions by cos(theta) and by the mass-matrix factors amplify input errors by at most ~3 here.
// Measured worst case over 2000 states: printed by the test (2.2e-6, qddot); 2e-5 leaves margin
// for other compilers and libm, and stays ~1000x below what a controller notices (the ASMC
// tolerates ±15 % model error, equations.md §6).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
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
  double worst_M = 0, worst_H = 0, worst_S = 0, worst_qddot = 0, worst_tau_gen = 0,
         worst_energy = 0;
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

    auv::Matrix6<double> M, M1;
    auv::Vector6<double> H, H1, qddot, tau_gen;
    auv::InputMatrix<double> S, S1;
    auv::dynamics(pd, q, qdot, vc, &M, &H, &S);
    auv::forward_dynamics(pd, q, qdot, vc, tau, &qddot);
    auv::mass_matrix(pd, q, &M1);
    auv::bias_vector(pd, q, qdot, vc, &H1);
    auv::input_matrix(pd, q, &S1);
    const auv::Vector6<float> af = qddot.cast<float>();
    const auv::Vector6<double> a = af.cast<double>();
    auv::inverse_dynamics(pd, q, qdot, vc, a, &tau_gen);
    const double T = auv::kinetic_energy(pd, q, qdot, vc);
    const double V = auv::potential_energy(pd, q);
    auv::Matrix6<float> Mf, M1f;
    auv::Vector6<float> Hf, H1f, qddotf, tau_genf;
    auv::InputMatrix<float> Sf, S1f;
    auv::dynamics(pf, qf, qdotf, vcf, &Mf, &Hf, &Sf);
    auv::forward_dynamics(pf, qf, qdotf, vcf, tauf, &qddotf);
    auv::mass_matrix(pf, qf, &M1f);
    auv::bias_vector(pf, qf, qdotf, vcf, &H1f);
    auv::input_matrix(pf, qf, &S1f);
    auv::inverse_dynamics(pf, qf, qdotf, vcf, af, &tau_genf);
    const float Tf = auv::kinetic_energy(pf, qf, qdotf, vcf);
    const float Vf = auv::potential_energy(pf, qf);

    worst_M = std::max({worst_M, relative_error(Mf, M), relative_error(M1f, M1)});
    worst_H = std::max({worst_H, relative_error(Hf, H), relative_error(H1f, H1)});
    worst_S = std::max({worst_S, relative_error(Sf, S), relative_error(S1f, S1)});
    worst_qddot = std::max(worst_qddot, relative_error(qddotf, qddot));
    worst_tau_gen = std::max(worst_tau_gen, relative_error(tau_genf, tau_gen));
    // The energies against the scale of their terms: V = -m g z + rho Vol g (z + ...) cancels
    // to near zero where the vehicle is almost neutrally buoyant.
    const double V_scale = std::abs(pd.params().m * pd.params().g * q(2)) + 1.0;
    worst_energy = std::max({worst_energy, std::abs(Tf - T) / std::max(std::abs(T), 1e-300),
                             std::abs(Vf - V) / V_scale});
  }
  std::printf(
      "float vs double, worst normwise relative error over 2000 states: M %.2e, H %.2e, "
      "S %.2e, qddot %.2e, tau_gen %.2e, T and V %.2e (tolerance %.0e)\n",
      worst_M, worst_H, worst_S, worst_qddot, worst_tau_gen, worst_energy, kTolerance);
  EXPECT_LE(worst_M, kTolerance);
  EXPECT_LE(worst_H, kTolerance);
  EXPECT_LE(worst_S, kTolerance);
  EXPECT_LE(worst_qddot, kTolerance);
  EXPECT_LE(worst_tau_gen, kTolerance);
  EXPECT_LE(worst_energy, kTolerance);
}

}  // namespace
