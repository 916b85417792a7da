// The benchmarks of bench_simd.cpp, for any batch type: `dynamics` and `forward_dynamics` of
// kLanes draws one after another against the kLanes draws in one batch. Each translation unit
// that instantiates them is compiled for its batch's architecture.
#pragma once

#include <benchmark/benchmark.h>

#include <array>

#include "micro_auv/model.hpp"
#include "remora/control/uncertainty.h"
#include "remora/simd/draw_batch.h"

namespace remora::bench {

namespace mauv = remora::micro_auv;

// kLanes per_parameter draws of the ±15 % and kLanes states near the benchmarks' usual one.
template <std::size_t kLanes>
struct SimdDraws {
  std::array<mauv::Params<double>, kLanes> params;
  std::array<mauv::PreparedParams<double>, kLanes> prepared;
  std::array<mauv::Vector6<double>, kLanes> q, qdot;
  std::array<mauv::Vector3<double>, kLanes> v_c;
  std::array<mauv::ThrustVector<double>, kLanes> tau;
  SimdDraws() {
    for (std::size_t i = 0; i < kLanes; ++i) {
      UncertaintyParams u;
      u.enabled = true;
      u.relative = 0.15;
      u.mode = UncertaintyParams::Mode::per_parameter;
      u.seed = 7 + i;
      params[i] = perturb_parameters(mauv::Params<double>{}, u).params;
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
template <class Batch>
struct BatchDraws {
  static constexpr std::size_t kLanes = simd::kLanes<Batch>;
  mauv::PreparedParams<Batch> prepared;
  mauv::Vector6<Batch> q, qdot;
  mauv::Vector3<Batch> v_c;
  mauv::ThrustVector<Batch> tau;
  explicit BatchDraws(const SimdDraws<kLanes>& d)
      : prepared(simd::params_of_draws<Batch, mauv::Params>(d.params)),
        q(simd::matrix_of_draws<Batch>(d.q)),
        qdot(simd::matrix_of_draws<Batch>(d.qdot)),
        v_c(simd::matrix_of_draws<Batch>(d.v_c)),
        tau(simd::matrix_of_draws<Batch>(d.tau)) {}

  mauv::EulerTrig<Batch> trig(bool vector_trig) const {
    return vector_trig ? mauv::euler_trig(q) : simd::lane_euler_trig<mauv::EulerTrig<Batch>>(q);
  }
};

// The counter `per_draw`: the time of one draw (an iteration computes kLanes).
inline void count_per_draw(benchmark::State& st, std::size_t lanes) {
  st.counters["per_draw"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * static_cast<double>(lanes),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <std::size_t kLanes>
void scalar_dynamics(benchmark::State& st) {
  SimdDraws<kLanes> d;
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
  count_per_draw(st, kLanes);
}

template <class Batch, bool kVectorTrig>
void simd_dynamics(benchmark::State& st) {
  const BatchDraws<Batch> b{SimdDraws<simd::kLanes<Batch>>{}};
  mauv::Matrix6<Batch> M;
  mauv::Vector6<Batch> H;
  mauv::InputMatrix<Batch> S;
  for (auto _ : st) {
    benchmark::DoNotOptimize(&b.q);
    mauv::dynamics(b.prepared, b.q, b.trig(kVectorTrig), b.qdot, b.v_c, &M, &H, &S);
    benchmark::DoNotOptimize(&M);
    benchmark::DoNotOptimize(&H);
    benchmark::DoNotOptimize(&S);
  }
  count_per_draw(st, simd::kLanes<Batch>);
}

template <std::size_t kLanes>
void scalar_forward_dynamics(benchmark::State& st) {
  SimdDraws<kLanes> d;
  mauv::Vector6<double> qddot;
  for (auto _ : st)
    for (std::size_t i = 0; i < kLanes; ++i) {
      benchmark::DoNotOptimize(d.q[i].data());
      mauv::forward_dynamics(d.prepared[i], d.q[i], d.qdot[i], d.v_c[i], d.tau[i], &qddot);
      benchmark::DoNotOptimize(qddot.data());
    }
  count_per_draw(st, kLanes);
}

template <class Batch, bool kVectorTrig>
void simd_forward_dynamics(benchmark::State& st) {
  const BatchDraws<Batch> b{SimdDraws<simd::kLanes<Batch>>{}};
  mauv::Vector6<Batch> qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(&b.q);
    mauv::forward_dynamics(b.prepared, b.q, b.trig(kVectorTrig), b.qdot, b.v_c, b.tau, &qddot);
    benchmark::DoNotOptimize(&qddot);
  }
  count_per_draw(st, simd::kLanes<Batch>);
}

}  // namespace remora::bench
