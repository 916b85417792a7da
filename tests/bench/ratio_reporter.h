// Google Benchmark console output plus ratios of medians measured in the same run (README:
// "a comparison is a ratio measured in the same run").
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace remora::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  /// Pairs (fast, slow): prints "ratio slow / fast = x (CPU time: y)" after the run, x of the
  /// real (wall) times, y of the CPU times: on a loaded machine the wall time includes the time
  /// the thread waited for a core, the CPU time does not.
  explicit RatioReporter(std::vector<std::pair<std::string, std::string>> ratios)
      : ratios_(std::move(ratios)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && r.repetitions <= 1))
        ns_[r.run_name.function_name] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
    }
  }

  void print_ratios() const {
    std::printf("\n");
    for (const auto& [fast, slow] : ratios_)
      if (ns_.count(fast) && ns_.count(slow))
        std::printf("ratio %s / %s = %.2f (CPU time: %.2f)\n", slow.c_str(), fast.c_str(),
                    ns_.at(slow).first / ns_.at(fast).first,
                    ns_.at(slow).second / ns_.at(fast).second);
  }

 private:
  std::vector<std::pair<std::string, std::string>> ratios_;
  std::map<std::string, std::pair<double, double>> ns_;  // real, CPU
};

/// Runs the registered benchmarks with a RatioReporter.
inline void run_with_ratios(int* argc, char** argv,
                            std::vector<std::pair<std::string, std::string>> ratios) {
  benchmark::Initialize(argc, argv);
  RatioReporter reporter(std::move(ratios));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
}

}  // namespace remora::bench
