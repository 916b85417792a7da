// Benchmarks of the closed loop ("Performance"): ns per closed-loop step (one plant step = 4
// model evaluations per substep, plus one controller update with the structured pseudo-inverse)
// and the wall time of the whole 60 s S3, beside the same loop with classical RK4 instead of the
// default exponential RK4 (_rk4), on the seed emitted in Lagrange's expanded form
// (micro_auv_expanded) and on the hand-written Newton–Euler model of the tests;
// the ratios come from the medians of the same run.
//
//   ./build/tests/bench/remora_bench_loop --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "remora/control/controller.h"
#include "micro_auv/model.hpp"
#include "micro_auv_expanded/model.hpp"
#include "bench/ratio_reporter.h"
#include "oracle/newton_euler.h"
#include "remora/control/plant.h"
#include "remora/app/closed_loop.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/app/shortest_decimal.h"

namespace {

using Generated = remora::micro_auv::Model;
using Expanded = remora::micro_auv_expanded::Model;

// The same Model interface over the hand-written Newton–Euler oracle (LDLT forward dynamics).
struct NewtonEuler {
  static constexpr std::string_view name = "micro_auv (Newton-Euler)";
  static constexpr int num_thrusters = 6;
  struct Params : Generated::Params {
    remora::oracle::Vehicle vehicle = remora::oracle::micro_auv_table1();
  };
  // The oracle derives nothing from its parameters ahead of time: its prepared form is Params.
  struct PreparedParams : Params {
    PreparedParams(const Params& p) : Params(p) {}  // NOLINT(google-explicit-constructor)
    const Params& params() const noexcept { return *this; }
  };
  using ThrustVector = Generated::ThrustVector;
  using InputMatrix = Generated::InputMatrix;
  static void forward_dynamics(const Params& p, const remora::Vector6& q,
                               const remora::Vector6& qdot, const Eigen::Vector3d& v_c_w,
                               const ThrustVector& tau, remora::Vector6* qddot) {
    *qddot = remora::oracle::forward_dynamics(p.vehicle, q, qdot, v_c_w, tau);
  }
  static void dynamics(const Params& p, const remora::Vector6& q, const remora::Vector6& qdot,
                       const Eigen::Vector3d& v_c_w, Eigen::Matrix<double, 6, 6>* M,
                       remora::Vector6* H, InputMatrix* S) {
    const auto g = remora::oracle::generalized_dynamics(p.vehicle, q, qdot, v_c_w);
    if (M) *M = g.M;
    if (H) *H = g.H;
    if (S) *S = g.S;
  }
  static void input_matrix(const Params& p, const remora::Vector6& q, InputMatrix* S) {
    dynamics(p, q, remora::Vector6::Zero(), Eigen::Vector3d::Zero(), nullptr, nullptr, S);
  }
  static void mass_matrix(const Params& p, const remora::Vector6& q,
                          Eigen::Matrix<double, 6, 6>* M) {
    dynamics(p, q, remora::Vector6::Zero(), Eigen::Vector3d::Zero(), M, nullptr, nullptr);
  }
  static void bias_vector(const Params& p, const remora::Vector6& q, const remora::Vector6& qdot,
                          const Eigen::Vector3d& v_c_w, remora::Vector6* H) {
    dynamics(p, q, qdot, v_c_w, nullptr, H, nullptr);
  }
  // M a + H (the controller's eq. 43), from the oracle's M and H.
  static void inverse_dynamics(const Params& p, const remora::Vector6& q,
                               const remora::Vector6& qdot, const Eigen::Vector3d& v_c_w,
                               const remora::Vector6& qddot, remora::Vector6* tau_gen) {
    const auto g = remora::oracle::generalized_dynamics(p.vehicle, q, qdot, v_c_w);
    *tau_gen = g.M * qddot + g.H;
  }
};

template <class Model>
void closed_loop_step(benchmark::State& st,
                      remora::Integrator integrator = remora::Integrator::exponential) {
  const typename Model::Params p;
  remora::PlantSettings settings;
  settings.integrator = integrator;
  remora::PlantState x0;
  x0.q << 0.5, -0.2, 0.3, 0.02, -0.03, 0.4;
  x0.qdot << 0.4, 0.05, 0.02, 0.01, 0.0, 0.05;
  remora::Plant<Model> plant(p, settings, x0);
  remora::SlidingModeController<Model> controller(p, remora::SlidingModeGains::asmc(), x0.q);
  remora::Vector6 V_d;
  V_d << 0.5, 0, 0, 0, 0, 0.05;
  const Eigen::Vector3d v_c(0.3, 0.3, 0);
  for (auto _ : st) {
    const auto& x = plant.state();
    const auto& u = controller.update(x.q, x.qdot, V_d, 1e-3, plant.frame());  // as the runner
    benchmark::DoNotOptimize(plant.step(u.tau, v_c));
    if (plant.time() > 5.0) {  // keep the state in a realistic range
      st.PauseTiming();
      plant.reset(x0);
      controller.reset(x0.q);
      st.ResumeTiming();
    }
  }
}

void generated_closed_loop_step(benchmark::State& st) { closed_loop_step<Generated>(st); }
void generated_closed_loop_step_rk4(benchmark::State& st) {
  closed_loop_step<Generated>(st, remora::Integrator::rk4);
}
void expanded_closed_loop_step(benchmark::State& st) { closed_loop_step<Expanded>(st); }
void newton_euler_closed_loop_step(benchmark::State& st) { closed_loop_step<NewtonEuler>(st); }

// S3 through the runner: without a time series (RunOptions{}, what `remora campaign` runs), or
// with the CSV and the JSON written to a temporary folder (what `remora run` writes).
template <class Model>
void s3_wall_time(benchmark::State& st, bool with_csv = false,
                  remora::Integrator integrator = remora::Integrator::exponential) {
  remora::Scenario s =
      remora::read_scenario_file(std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/S3.yaml");
  s.plant_integrator = integrator;
  s.set_seed(1);  // a draw that completes S3 (README)
  const typename Model::Params nominal;
  remora::RunOptions options;
  if (with_csv) {
    options.out_dir =
        (std::filesystem::temp_directory_path() / ("remora_bench_s3_" + std::to_string(::getpid())))
            .string();
    std::filesystem::create_directories(options.out_dir);
  }
  for (auto _ : st) {
    const auto r =
        remora::run_closed_loop<Model>(s, nominal, {"s1", "s2", "s3", "d1", "d2", "d3"}, options);
    if (!r.completed) st.SkipWithError("S3 did not complete");
    benchmark::DoNotOptimize(r.final_q.data());
    st.counters["forward_dynamics_calls"] = static_cast<double>(4 * r.rk4_substeps);
  }
  if (with_csv) std::filesystem::remove_all(options.out_dir);
}

void generated_s3_60s(benchmark::State& st) { s3_wall_time<Generated>(st); }
void generated_s3_60s_csv(benchmark::State& st) { s3_wall_time<Generated>(st, true); }
void generated_s3_60s_rk4(benchmark::State& st) {
  s3_wall_time<Generated>(st, false, remora::Integrator::rk4);
}
void expanded_s3_60s(benchmark::State& st) { s3_wall_time<Expanded>(st); }
void newton_euler_s3_60s(benchmark::State& st) { s3_wall_time<NewtonEuler>(st); }

// The CSV's number text: write_shortest_decimal (std::to_chars' digits, the CSV's one layout)
// against fmt's "{}", the same text, over the same run-like values (uniform in [-1000, 1000]).
std::vector<double> run_like_values() {
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> value(-1000.0, 1000.0);
  std::vector<double> v(4096);
  for (double& x : v) x = value(random);
  return v;
}
void csv_shortest_decimal(benchmark::State& st) {
  const std::vector<double> values = run_like_values();
  char text[remora::kShortestDecimalRoom];
  for (auto _ : st)
    for (const double x : values) {
      benchmark::DoNotOptimize(remora::write_shortest_decimal(x, text));
      benchmark::ClobberMemory();
    }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(values.size()));
}
void csv_fmt_decimal(benchmark::State& st) {
  const std::vector<double> values = run_like_values();
  char text[remora::kShortestDecimalRoom];
  for (auto _ : st)
    for (const double x : values) {
      benchmark::DoNotOptimize(fmt::format_to(text, "{}", x));
      benchmark::ClobberMemory();
    }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(values.size()));
}

BENCHMARK(csv_shortest_decimal);
BENCHMARK(csv_fmt_decimal);
BENCHMARK(generated_closed_loop_step);
BENCHMARK(generated_closed_loop_step_rk4);
BENCHMARK(expanded_closed_loop_step);
BENCHMARK(newton_euler_closed_loop_step);
BENCHMARK(generated_s3_60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(generated_s3_60s_csv)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(generated_s3_60s_rk4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(expanded_s3_60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(newton_euler_s3_60s)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  remora::bench::run_with_ratios(&argc, argv,
                                 {{"generated_closed_loop_step", "expanded_closed_loop_step"},
                                  {"generated_closed_loop_step", "generated_closed_loop_step_rk4"},
                                  {"generated_closed_loop_step", "newton_euler_closed_loop_step"},
                                  {"generated_s3_60s", "expanded_s3_60s"},
                                  {"generated_s3_60s", "generated_s3_60s_rk4"},
                                  {"generated_s3_60s", "newton_euler_s3_60s"},
                                  {"generated_s3_60s", "generated_s3_60s_csv"},
                                  {"csv_shortest_decimal", "csv_fmt_decimal"}});
  benchmark::Shutdown();
  return 0;
}
