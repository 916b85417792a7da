// The generated model on SIMD batches of draws (remora/simd/draw_batch.h), four lanes of AVX2
// (test_simd_model) or eight of AVX-512 (test_simd_model_avx512): each lane of M, H, S
// and q̈ is the scalar model's result for that lane's draw and state — bit for bit with the C
// library's sines and cosines, within a few ulps with xsimd's vectorised ones. The scalar
// reference is the model library's own double instantiation, compiled without the SIMD flags.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "micro_auv/model.hpp"
#include "random_pose.h"
#include "remora/control/uncertainty.h"
#include "remora/simd/draw_batch.h"

namespace {

namespace mauv = remora::micro_auv;
#ifdef REMORA_SIMD_AVX512
using Batch = xsimd::batch<double, xsimd::avx512f>;
bool processor_has_arch() { return xsimd::available_architectures().avx512f != 0; }
constexpr const char* kArch = "AVX-512";
#else
using Batch = xsimd::batch<double, xsimd::avx2>;
bool processor_has_arch() { return xsimd::available_architectures().avx2 != 0; }
constexpr const char* kArch = "AVX2";
#endif
constexpr std::size_t kLanes = remora::simd::kLanes<Batch>;
using remora::simd::lane;

// kLanes draws of the ±15 % (per_parameter, one seed each) with a state each.
struct Draws {
  std::array<mauv::Params<double>, kLanes> params;
  std::array<mauv::Vector6<double>, kLanes> q, qdot;
  std::array<mauv::Vector3<double>, kLanes> v_c;
  std::array<mauv::ThrustVector<double>, kLanes> tau;
};

Draws random_draws(std::uint64_t seed) {
  Draws d;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> velocity(-1.5, 1.5), thrust(-10.0, 10.0);
  for (std::size_t i = 0; i < kLanes; ++i) {
    remora::UncertaintyParams u;
    u.enabled = true;
    u.relative = 0.15;
    u.mode = remora::UncertaintyParams::Mode::per_parameter;
    u.seed = seed * 100 + i;
    d.params[i] = remora::perturb_parameters(mauv::Params<double>{}, u).params;
    d.q[i] = remora::test::random_pose(rng);
    for (int k = 0; k < 6; ++k) d.qdot[i](k) = velocity(rng);
    for (int k = 0; k < 3; ++k) d.v_c[i](k) = 0.3 * velocity(rng);
    for (int k = 0; k < mauv::kNumThrusters; ++k) d.tau[i](k) = thrust(rng);
  }
  return d;
}

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof a);
  std::memcpy(&y, &b, sizeof b);
  return x == y;
}

template <int R, int C>
void expect_lane_bits(const Eigen::Matrix<Batch, R, C>& batch,
                      const Eigen::Matrix<double, R, C>& scalar, std::size_t i, const char* what) {
  const Eigen::Matrix<double, R, C> got = lane(batch, i);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c)
      EXPECT_TRUE(same_bits(got(r, c), scalar(r, c)))
          << what << "(" << r << ", " << c << ") lane " << i << ": " << got(r, c) << " against "
          << scalar(r, c);
}

class SimdModel : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!processor_has_arch()) GTEST_SKIP() << "this processor has no " << kArch;
  }
};

TEST_F(SimdModel, EveryLaneIsTheScalarModelBitForBitWithTheLibrarysTrig) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Draws d = random_draws(seed);
    const mauv::PreparedParams<Batch> prepared(
        remora::simd::params_of_draws<Batch, mauv::Params>(d.params));
    const mauv::Vector6<Batch> q = remora::simd::matrix_of_draws<Batch>(d.q);
    const mauv::Vector6<Batch> qdot = remora::simd::matrix_of_draws<Batch>(d.qdot);
    const mauv::Vector3<Batch> v_c = remora::simd::matrix_of_draws<Batch>(d.v_c);
    const mauv::ThrustVector<Batch> tau = remora::simd::matrix_of_draws<Batch>(d.tau);
    const auto trig = remora::simd::lane_euler_trig<mauv::EulerTrig<Batch>>(q);
    mauv::Matrix6<Batch> M;
    mauv::Vector6<Batch> H, qddot;
    mauv::InputMatrix<Batch> S;
    mauv::dynamics(prepared, q, trig, qdot, v_c, &M, &H, &S);
    mauv::forward_dynamics(prepared, q, trig, qdot, v_c, tau, &qddot);
    for (std::size_t i = 0; i < kLanes; ++i) {
      SCOPED_TRACE("seed " + std::to_string(seed));
      const mauv::PreparedParams<double> p(d.params[i]);
      mauv::Matrix6<double> M1;
      mauv::Vector6<double> H1, qddot1;
      mauv::InputMatrix<double> S1;
      mauv::dynamics(p, d.q[i], d.qdot[i], d.v_c[i], &M1, &H1, &S1);
      mauv::forward_dynamics(p, d.q[i], d.qdot[i], d.v_c[i], d.tau[i], &qddot1);
      expect_lane_bits(M, M1, i, "M");
      expect_lane_bits(H, H1, i, "H");
      expect_lane_bits(S, S1, i, "S");
      expect_lane_bits(qddot, qddot1, i, "qddot");
    }
  }
}

// xsimd's sin and cos (euler_trig on a batch) against the C library's: q̈ within 1e-13 of its
// scale, lane by lane.
TEST_F(SimdModel, XsimdsTrigGivesTheScalarModelToAFewUlps) {
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Draws d = random_draws(seed);
    const mauv::PreparedParams<Batch> prepared(
        remora::simd::params_of_draws<Batch, mauv::Params>(d.params));
    const mauv::Vector6<Batch> q = remora::simd::matrix_of_draws<Batch>(d.q);
    mauv::Vector6<Batch> qddot;
    mauv::forward_dynamics(prepared, q, mauv::euler_trig(q),
                           remora::simd::matrix_of_draws<Batch>(d.qdot),
                           remora::simd::matrix_of_draws<Batch>(d.v_c),
                           remora::simd::matrix_of_draws<Batch>(d.tau), &qddot);
    for (std::size_t i = 0; i < kLanes; ++i) {
      mauv::Vector6<double> reference;
      mauv::forward_dynamics(mauv::PreparedParams<double>(d.params[i]), d.q[i], d.qdot[i], d.v_c[i],
                             d.tau[i], &reference);
      const double error =
          (lane(qddot, i) - reference).cwiseAbs().maxCoeff() / (1.0 + reference.norm());
      worst = std::max(worst, error);
    }
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(worst, 0.0) << "xsimd's sin and cos equal the C library's everywhere here: the "
                           "bit-for-bit test above does not need lane_euler_trig";
}

TEST(DrawBatch, LanesRoundTripAndParametersKeepTheirDraw) {
  std::array<double, kLanes> values{};
  for (std::size_t i = 0; i < kLanes; ++i) values[i] = 0.5 + static_cast<double>(i);
  if (!processor_has_arch()) GTEST_SKIP() << "this processor has no " << kArch;
  const Batch b = remora::simd::batch_of<Batch>(values);
  for (std::size_t i = 0; i < kLanes; ++i) EXPECT_EQ(lane(b, i), values[i]);
  const Draws d = random_draws(3);
  const mauv::Params<Batch> p = remora::simd::params_of_draws<Batch, mauv::Params>(d.params);
  for (std::size_t i = 0; i < kLanes; ++i) {
    EXPECT_EQ(lane(p.N_rr, i), d.params[i].N_rr);
    EXPECT_EQ(lane(p.m, i), d.params[i].m);
  }
}

}  // namespace
