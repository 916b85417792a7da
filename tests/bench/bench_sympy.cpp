// The generated model beside a SymPy-derived C of the same model (tests/bench/sympy_model.py;
// docs/performance.md), in one run: `dynamics` (M + H + S) against each SymPy variant, and
// `forward_dynamics` against the SymPy C + Eigen's LLT. Ratios of the medians are printed at the
// end. The SymPy C is compiled with the generated model's optimisation flags.
//
//   ./build/tests/bench/remora_bench_sympy --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "bench/ratio_reporter.h"
#include "bench/sympy_reference.h"

namespace {

namespace sr = remora::sympy_reference;

/// The state of tests/bench/bench_dynamics.cpp.
struct State {
  sr::Vector6 q, qdot;
  sr::Vector3 v_c_w;
  sr::ThrustVector tau;
  State() {
    q << 0.3, -0.2, 1.1, 0.12, -0.25, 0.7;
    qdot << 0.4, -0.1, 0.05, 0.08, -0.03, 0.2;
    v_c_w << 0.5, 0.5, 0.0;
    tau << 1.0, 0.8, -0.3, 0.2, 0.25, -0.1;
  }
};

void generated_dynamics(benchmark::State& st) {
  const sr::RemoraModel model{sr::Params{}};
  State s;
  sr::Matrix6 M;
  sr::Vector6 H;
  sr::InputMatrix S;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    model.dynamics(s.q, s.qdot, s.v_c_w, &M, &H, &S);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(S.data());
  }
}

template <typename Struct>
void sympy_dynamics(benchmark::State& st, sr::SympyDynamics<Struct> f, const Struct& p) {
  State s;
  sr::SympyOutputs out;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    sr::sympy_dynamics(f, p, s.q, s.qdot, s.v_c_w, &out);
    benchmark::DoNotOptimize(out.M.data());
    benchmark::DoNotOptimize(out.H.data());
    benchmark::DoNotOptimize(out.S.data());
  }
}

void sympy_dynamics_angles(benchmark::State& st) {
  sympy_dynamics<sr::AnglesParams>(st, micro_auv_sympy_dynamics_angles,
                                   sr::angles_params(sr::Params{}));
}
void sympy_dynamics_hoisted(benchmark::State& st) {
  sympy_dynamics<sr::VectorsParams>(st, micro_auv_sympy_dynamics_hoisted,
                                    sr::vectors_params(sr::Params{}));
}
void sympy_dynamics_basic(benchmark::State& st) {
  sympy_dynamics<sr::VectorsParams>(st, micro_auv_sympy_dynamics_basic,
                                    sr::vectors_params(sr::Params{}));
}

void generated_forward_dynamics(benchmark::State& st) {
  const sr::RemoraModel model{sr::Params{}};
  State s;
  sr::Vector6 qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    model.forward_dynamics(s.q, s.qdot, s.v_c_w, s.tau, &qddot);
    benchmark::DoNotOptimize(qddot.data());
  }
}

template <typename Struct>
void sympy_forward_dynamics(benchmark::State& st, sr::SympyDynamics<Struct> f, const Struct& p) {
  State s;
  sr::SympyOutputs work;
  sr::Vector6 qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    sr::sympy_forward_dynamics(f, p, s.q, s.qdot, s.v_c_w, s.tau, &work, &qddot);
    benchmark::DoNotOptimize(qddot.data());
  }
}

void sympy_llt_forward_dynamics_angles(benchmark::State& st) {
  sympy_forward_dynamics<sr::AnglesParams>(st, micro_auv_sympy_dynamics_angles,
                                           sr::angles_params(sr::Params{}));
}
void sympy_llt_forward_dynamics_hoisted(benchmark::State& st) {
  sympy_forward_dynamics<sr::VectorsParams>(st, micro_auv_sympy_dynamics_hoisted,
                                            sr::vectors_params(sr::Params{}));
}
void sympy_llt_forward_dynamics_basic(benchmark::State& st) {
  sympy_forward_dynamics<sr::VectorsParams>(st, micro_auv_sympy_dynamics_basic,
                                            sr::vectors_params(sr::Params{}));
}

BENCHMARK(generated_dynamics);
BENCHMARK(sympy_dynamics_angles);
BENCHMARK(sympy_dynamics_hoisted);
BENCHMARK(sympy_dynamics_basic);
BENCHMARK(generated_forward_dynamics);
BENCHMARK(sympy_llt_forward_dynamics_angles);
BENCHMARK(sympy_llt_forward_dynamics_hoisted);
BENCHMARK(sympy_llt_forward_dynamics_basic);

}  // namespace

int main(int argc, char** argv) {
  remora::bench::run_with_ratios(
      &argc, argv,
      {{"generated_dynamics", "sympy_dynamics_angles"},
       {"generated_dynamics", "sympy_dynamics_hoisted"},
       {"generated_dynamics", "sympy_dynamics_basic"},
       {"generated_forward_dynamics", "sympy_llt_forward_dynamics_angles"},
       {"generated_forward_dynamics", "sympy_llt_forward_dynamics_hoisted"},
       {"generated_forward_dynamics", "sympy_llt_forward_dynamics_basic"}});
  benchmark::Shutdown();
  return 0;
}
