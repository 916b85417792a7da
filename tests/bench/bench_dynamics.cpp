// Benchmarks of the generated model ("Performance"): ns per dynamics (M + H + S) and per
// forward_dynamics call for the seed vehicle, beside the same quantities from the hand-written
// Newton–Euler model of the tests, from the seed emitted in Lagrange's expanded form
// (micro_auv_expanded, remora-gen --form expanded), the same two functions in float, and the
// generator's wall time. Ratios are computed from the medians of the same run and printed at the end.
//
//   ./build/tests/bench/remora_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "micro_auv/model.hpp"
#include "micro_auv_expanded/model.hpp"
#include "bench/ratio_reporter.h"
#include "cli/many_thrusters.h"
#include "oracle/newton_euler.h"

namespace {

using Model = remora::micro_auv::Model;

struct State {
  remora::micro_auv::Vector6<double> q, qdot;
  remora::micro_auv::Vector3<double> v_c_w;
  Model::ThrustVector tau;
  State() {
    q << 0.3, -0.2, 1.1, 0.12, -0.25, 0.7;
    qdot << 0.4, -0.1, 0.05, 0.08, -0.03, 0.2;
    v_c_w << 0.5, 0.5, 0.0;
    tau << 1.0, 0.8, -0.3, 0.2, 0.25, -0.1;
  }
};

// The Vector6, Matrix6 and thrust types of both forms are the same Eigen types.
template <typename M>
void dynamics_of(benchmark::State& st) {
  const typename M::PreparedParams p;  // prepared once, as the plant and the controller hold it
  State s;
  remora::micro_auv::Matrix6<double> matrix;
  remora::micro_auv::Vector6<double> H;
  typename M::InputMatrix S;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    M::dynamics(p, s.q, s.qdot, s.v_c_w, &matrix, &H, &S);
    benchmark::DoNotOptimize(matrix.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(S.data());
  }
}

template <typename M>
void forward_dynamics_of(benchmark::State& st) {
  const typename M::PreparedParams p;  // prepared once, as the plant and the controller hold it
  State s;
  remora::micro_auv::Vector6<double> qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    M::forward_dynamics(p, s.q, s.qdot, s.v_c_w, s.tau, &qddot);
    benchmark::DoNotOptimize(qddot.data());
  }
}

using Expanded = remora::micro_auv_expanded::Model;
void generated_dynamics(benchmark::State& st) { dynamics_of<Model>(st); }
void generated_forward_dynamics(benchmark::State& st) { forward_dynamics_of<Model>(st); }
void expanded_dynamics(benchmark::State& st) { dynamics_of<Expanded>(st); }
void expanded_forward_dynamics(benchmark::State& st) { forward_dynamics_of<Expanded>(st); }

// The same two functions instantiated for float (what examples/firmware runs on a Cortex-M4F),
// at the same state rounded to float.
void generated_dynamics_float(benchmark::State& st) {
  const remora::micro_auv::PreparedParams<float> p;
  const State s;
  const remora::micro_auv::Vector6<float> q = s.q.cast<float>(), qdot = s.qdot.cast<float>();
  const remora::micro_auv::Vector3<float> v_c_w = s.v_c_w.cast<float>();
  remora::micro_auv::Matrix6<float> M;
  remora::micro_auv::Vector6<float> H;
  remora::micro_auv::InputMatrix<float> S;
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    remora::micro_auv::dynamics(p, q, qdot, v_c_w, &M, &H, &S);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(S.data());
  }
}

void generated_forward_dynamics_float(benchmark::State& st) {
  const remora::micro_auv::PreparedParams<float> p;
  const State s;
  const remora::micro_auv::Vector6<float> q = s.q.cast<float>(), qdot = s.qdot.cast<float>();
  const remora::micro_auv::Vector3<float> v_c_w = s.v_c_w.cast<float>();
  const remora::micro_auv::ThrustVector<float> tau = s.tau.cast<float>();
  remora::micro_auv::Vector6<float> qddot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    remora::micro_auv::forward_dynamics(p, q, qdot, v_c_w, tau, &qddot);
    benchmark::DoNotOptimize(qddot.data());
  }
}

void newton_euler_dynamics(benchmark::State& st) {
  const auto vehicle = remora::oracle::micro_auv_table1();
  State s;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto g = remora::oracle::generalized_dynamics(vehicle, s.q, s.qdot, s.v_c_w);
    benchmark::DoNotOptimize(g.M.data());
    benchmark::DoNotOptimize(g.H.data());
    benchmark::DoNotOptimize(g.S.data());
  }
}

void newton_euler_forward_dynamics(benchmark::State& st) {
  const auto vehicle = remora::oracle::micro_auv_table1();
  State s;
  const Eigen::VectorXd tau = s.tau;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto qddot = remora::oracle::forward_dynamics(vehicle, s.q, s.qdot, s.v_c_w, tau);
    benchmark::DoNotOptimize(qddot.data());
  }
}

void generator_wall_time(benchmark::State& st) {
  const std::string cmd = std::string("'") + REMORA_GEN + "' '" + REMORA_SOURCE_DIR +
                          "/generator/vehicles/micro_auv.yaml' --out /tmp/remora-bench-gen --quiet";
  for (auto _ : st)
    if (std::system(cmd.c_str()) != 0) st.SkipWithError("remora-gen failed");
}

// remora-gen on a vehicle of `thrusters` thrusters (tests/cli/many_thrusters.h): its cost grows
// about linearly with the number; the ratio of 1000 to 100 thrusters says how nearly.
void generator_thrusters(benchmark::State& st, int thrusters) {
  const std::string dir = "/tmp/remora-bench-gen-" + std::to_string(thrusters);
  std::filesystem::create_directories(dir);
  std::ifstream seed(std::string(REMORA_SOURCE_DIR) + "/generator/vehicles/micro_auv.yaml");
  const std::string text((std::istreambuf_iterator<char>(seed)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/many.yaml") << remora::test::many_thruster_vehicle(text, thrusters);
  const std::string cmd =
      std::string("'") + REMORA_GEN + "' '" + dir + "/many.yaml' --out '" + dir + "/out' --quiet";
  for (auto _ : st)
    if (std::system(cmd.c_str()) != 0) st.SkipWithError("remora-gen failed");
}

BENCHMARK(generated_dynamics);
BENCHMARK(expanded_dynamics);
BENCHMARK(newton_euler_dynamics);
BENCHMARK(generated_dynamics_float);
BENCHMARK(generated_forward_dynamics_float);
BENCHMARK(generated_forward_dynamics);
BENCHMARK(expanded_forward_dynamics);
BENCHMARK(newton_euler_forward_dynamics);
BENCHMARK(generator_wall_time)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(generator_thrusters, 100, 100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(generator_thrusters, 1000, 1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  remora::bench::run_with_ratios(
      &argc, argv,
      {{"generated_dynamics", "expanded_dynamics"},
       {"generated_forward_dynamics", "expanded_forward_dynamics"},
       {"generated_dynamics", "newton_euler_dynamics"},
       {"generated_forward_dynamics", "newton_euler_forward_dynamics"},
       {"generated_dynamics_float", "generated_dynamics"},
       {"generated_forward_dynamics_float", "generated_forward_dynamics"},
       {"generator_thrusters/100", "generator_thrusters/1000"}});
  for (std::size_t i = 0; i < remora::micro_auv::kFunctionCosts.size(); ++i) {
    const auto& f = remora::micro_auv::kFunctionCosts[i];
    const auto& e = remora::micro_auv_expanded::kFunctionCosts[i];
    std::printf(
        "ops %-18s %5d factored, %5d expanded (after factoring+CSE; %6d and %6d as trees)\n",
        std::string(f.name).c_str(), f.ops, e.ops, f.ops_before_cse, e.ops_before_cse);
  }
  benchmark::Shutdown();
  return 0;
}
