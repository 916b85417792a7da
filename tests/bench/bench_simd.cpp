// The generated model per draw, one draw at a time against four draws in the lanes of an AVX2
// register (remora/simd/draw_batch.h), in one run: `dynamics` (M + H + S) and
// `forward_dynamics` of four draws, each with its own parameters and state. The batch runs with
// the C library's sines and cosines lane by lane (bit for bit the scalar results) and with
// xsimd's vectorised ones. Each iteration computes the four draws, one after another or as one
// batch; the counter `per_draw` is the time per draw. Ratios of the medians are printed at the
// end.
//
//   ./build/tests/bench/remora_bench_simd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>

#include "bench/ratio_reporter.h"
#include "micro_auv/model.hpp"
#include "remora/control/uncertainty.h"
#include "remora/simd/draw_batch.h"

namespace {

namespace mauv = remora::micro_auv;
using Batch = xsimd::batch<double, xsimd::avx2>;
constexpr std::size_t kLanes = remora::simd::kLanes<Batch>;

// Four per_parameter draws of the ±15 % and four states near the bench's usual one.
struct Draws {
  std::array<mauv::Params<double>, kLanes> params;
  std::array<mauv::PreparedParams<double>, kLanes> prepared;
  std::array<mauv::Vector6<double>, kLanes> q, qdot;
  std::array<mauv::Vector3<double>, kLanes> v_c;
  std::array<mauv::ThrustVector<double>, kLanes> tau;
  Draws() {
    for (std::size_t i = 0; i < kLanes; ++i) {
      remora::UncertaintyParams u;
      u.enabled = true;
      u.relative = 0.15;
      u.mode = remora::UncertaintyParams::Mode::per_parameter;
      u.seed = 7 + i;
      params[i] = remora::perturb_parameters(mauv::Params<double>{}, u).params;
      prepared[i] = mauv::PreparedParams<double>(params[i]);
      const double d = 0.01 * static_cast<double>(i);
      q[i] << 0.3 + d, -0.2, 1.1, 0.12 + d, -0.25, 0.7 - d;
      qdot[i] << 0.4, -0.1 + d, 0.05, 0.08, -0.03 + d, 0.2;
      v_c[i] << 0.5, 0.5 - d, 0.0;
      tau[i].setConstant(0.5 + d);
    }
  }
};

// The same draws in batches.
struct BatchDraws {
  mauv::PreparedParams<Batch> prepared;
  mauv::Vector6<Batch> q, qdot;
  mauv::Vector3<Batch> v_c;
  mauv::ThrustVector<Batch> tau;
  explicit BatchDraws(const Draws& d)
      : prepared(remora::simd::params_of_draws<Batch, mauv::Params>(d.params)),
        q(remora::simd::matrix_of_draws<Batch>(d.q)),
        qdot(remora::simd::matrix_of_draws<Batch>(d.qdot)),
        v_c(remora::simd::matrix_of_draws<Batch>(d.v_c)),
        tau(remora::simd::matrix_of_draws<Batch>(d.tau)) {}
};

void per_draw(benchmark::State& st) {
  st.counters["per_draw"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kLanes,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void scalar_dynamics(benchmark::State& st) {
  Draws d;
  mauv::Matrix6<double> M;
  mauv::Vector6<double> H;
  mauv::InputMatrix<double> S;
  for (auto _ : st)
    for (std::size_t i = 0; i < kLanes; ++i) {
      benchmark::DoNotOptimize(d.q[i].data());
      mauv::dynamics(d.prepared[i], d.q[i], d.qdot[i], d.v_c[i], &M, &H, &S);
      benchmark::DoNotOptimize(M.data());
      benchmark::DoNotOptimize(H.data());
      benchmark::DoNotOptimize(S.data());
    }
  per_draw(st);
}

template <bool kVectorTrig>
void simd_dynamics(benchmark::State& st) {
  BatchDraws b{Draws{}};
  mauv::Matrix6<Batch> M;
  mauv::Vector6<Batch> H;
  mauv::InputMatrix<Batch> S;
  for (auto _ : st) {
    benchmark::DoNotOptimize(&b.q);
    const mauv::EulerTrig<Batch> trig =
        kVectorTrig ? mauv::euler_trig(b.q)
                    : remora::simd::lane_euler_trig<mauv::EulerTrig<Batch>>(b.q);
    mauv::dynamics(b.prepared, b.q, trig, b.qdot, b.v_c, &M, &H, &S);
    benchmark::DoNotOptimize(&M);
    benchmark::DoNotOptimize(&H);
    benchmark::DoNotOptimize(&S);
  }
  per_draw(st);
}
void simd_dynamics_library_trig(benchmark::State& st) { simd_dynamics<false>(st); }
void simd_dynamics_xsimd_trig(benchmark::State& st) { simd_dynamics<true>(st); }

void scalar_forward_dynamics(benchmark::State& st) {
  Draws d;
  mauv::Vector6<double> qddot;
  for (auto _ : st)
    for (std::size_t i = 0; i < kLanes; ++i) {
      benchmark::DoNotOptimize(d.q[i].data());
      mauv::forward_dynamics(d.prepared[i], d.q[i], d.qdot[i], d.v_c[i], d.tau[i], &qddot);
      benchmark::DoNotOptimize(qddot.data());
    }
  per_draw(st);
}

template <bool kVectorTrig>
void simd_forward_dynamics(benchmark::State& st) {
  BatchDraws b{Draws{}};
  mauv::Vector6<Batch> qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(&b.q);
    const mauv::EulerTrig<Batch> trig =
        kVectorTrig ? mauv::euler_trig(b.q)
                    : remora::simd::lane_euler_trig<mauv::EulerTrig<Batch>>(b.q);
    mauv::forward_dynamics(b.prepared, b.q, trig, b.qdot, b.v_c, b.tau, &qddot);
    benchmark::DoNotOptimize(&qddot);
  }
  per_draw(st);
}
void simd_forward_dynamics_library_trig(benchmark::State& st) { simd_forward_dynamics<false>(st); }
void simd_forward_dynamics_xsimd_trig(benchmark::State& st) { simd_forward_dynamics<true>(st); }

BENCHMARK(scalar_dynamics);
BENCHMARK(simd_dynamics_library_trig);
BENCHMARK(simd_dynamics_xsimd_trig);
BENCHMARK(scalar_forward_dynamics);
BENCHMARK(simd_forward_dynamics_library_trig);
BENCHMARK(simd_forward_dynamics_xsimd_trig);

}  // namespace

int main(int argc, char** argv) {
  if (!xsimd::available_architectures().avx2) {
    std::printf("remora_bench_simd: this processor has no AVX2; nothing measured\n");
    return 0;
  }
  remora::bench::run_with_ratios(&argc, argv,
                                 {{"simd_dynamics_library_trig", "scalar_dynamics"},
                                  {"simd_dynamics_xsimd_trig", "scalar_dynamics"},
                                  {"simd_forward_dynamics_library_trig", "scalar_forward_dynamics"},
                                  {"simd_forward_dynamics_xsimd_trig", "scalar_forward_dynamics"}});
  benchmark::Shutdown();
  return 0;
}
