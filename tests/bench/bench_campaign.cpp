// Benchmark of a campaign's throughput ("Performance"): shard 1/20 of the 1000-draw S3 campaign
// (the draws i = 0, 20, …, 980 of per_parameter, campaign seed 2019 = the scenario's, × ASMC, SMC,
// CTC-PD = 150 runs: a systematic sample of the campaign the target is about), run in-process
// through run_campaign into a temporary folder, on 1 and on 2 worker threads. A run is one row of
// runs.csv (one draw × one controller). `runs_per_s` is runs per second of wall time;
// `runs_per_cpu_s` runs per second of the process's CPU time (all threads: what one core gives
// when the machine is shared); `completed` the share of runs that completed (the others stop
// where they fail). The campaigns run their draws in SIMD lanes (CampaignOptions::simd, the
// default); the `_simd_off` ones one at a time, the reference path, for the same-run ratio. The
// 2-thread / 1-thread scaling is the ratio of the wall-time medians printed after the table.
// `s3_campaign_summary` times what runs on one thread after the runs.
//
//   ./build/tests/bench/remora_bench_campaign --benchmark_repetitions=5
//       --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <ctime>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "bench/ratio_reporter.h"
#include "remora/app/campaign.h"

namespace {

namespace fs = std::filesystem;

constexpr long kDraws = 1000;  // the campaign
constexpr int kShards = 20;    // of which shard 1 is run

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The share of rows of a runs.csv whose outcome (the 8th column) is `completed`.
double completed_share(const std::string& runs_csv) {
  std::ifstream in(runs_csv);
  std::string line;
  std::getline(in, line);  // header
  long rows = 0, completed = 0;
  while (std::getline(in, line)) {
    ++rows;
    completed += line.find(",completed,") != std::string::npos;
  }
  return rows > 0 ? static_cast<double>(completed) / static_cast<double>(rows) : 0.0;
}

void s3_campaign(benchmark::State& st, int jobs, bool simd = true) {
  const fs::path out =
      fs::temp_directory_path() / ("remora_bench_campaign_" + std::to_string(::getpid()) + "_" +
                                   std::to_string(jobs) + (simd ? "_simd" : ""));
  remora::CampaignOptions o;
  o.scenario_file = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/S3.yaml";
  o.runs = kDraws;
  o.shard = 1;
  o.shards = kShards;
  o.mode = remora::UncertaintyParams::Mode::per_parameter;
  o.jobs = jobs;
  o.simd = simd;
  o.out_dir = out.string();
  long rows = 0;
  double cpu = 0.0, completed = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    fs::remove_all(out);
    st.ResumeTiming();
    const double cpu0 = process_cpu_seconds();
    const remora::CampaignReport r = remora::run_campaign(o);
    cpu += process_cpu_seconds() - cpu0;
    if (r.ran != r.tasks) st.SkipWithError("the campaign did not run every task");
    rows += r.ran;
    st.PauseTiming();
    completed = completed_share(r.runs_csv);
    st.ResumeTiming();
  }
  fs::remove_all(out);
  st.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
  st.counters["runs_per_cpu_s"] = cpu > 0 ? static_cast<double>(rows) / cpu : 0.0;
  st.counters["completed"] = completed;
}

// The part of a campaign that runs on one thread after the runs: summary.json (statistics and
// bootstrap intervals) and its table, from the shard's runs.csv. It bounds the scaling.
void s3_campaign_summary(benchmark::State& st) {
  const fs::path out = fs::temp_directory_path() /
                       ("remora_bench_campaign_" + std::to_string(::getpid()) + "_summary");
  remora::CampaignOptions o;
  o.scenario_file = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/S3.yaml";
  o.runs = kDraws;
  o.shard = 1;
  o.shards = kShards;
  o.out_dir = out.string();
  const remora::CampaignReport r = remora::run_campaign(o);
  std::ifstream in(r.runs_csv);
  const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove_all(out);
  for (auto _ : st) {
    const std::string summary = remora::campaign_summary_json(csv, 2019);
    benchmark::DoNotOptimize(remora::campaign_summary_table(summary).data());
  }
}

void s3_campaign_1_thread(benchmark::State& st) { s3_campaign(st, 1); }
void s3_campaign_2_threads(benchmark::State& st) { s3_campaign(st, 2); }
void s3_campaign_1_thread_simd_off(benchmark::State& st) { s3_campaign(st, 1, false); }
void s3_campaign_2_threads_simd_off(benchmark::State& st) { s3_campaign(st, 2, false); }

// One campaign per iteration; the CPU column is the whole process's (every worker thread).
BENCHMARK(s3_campaign_1_thread)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(s3_campaign_2_threads)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(s3_campaign_1_thread_simd_off)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(s3_campaign_2_threads_simd_off)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(s3_campaign_summary)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  remora::bench::run_with_ratios(&argc, argv,
                                 {{"s3_campaign_2_threads", "s3_campaign_1_thread"},
                                  {"s3_campaign_1_thread", "s3_campaign_1_thread_simd_off"},
                                  {"s3_campaign_2_threads", "s3_campaign_2_threads_simd_off"}});
  benchmark::Shutdown();
  return 0;
}
