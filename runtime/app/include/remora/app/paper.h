// `remora paper`: the paper's four scenarios for the three controllers, Table 3 ours beside the
// paper's, and the section-5 observations beside what we measure (spec §6–7).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/runner.h"

namespace remora {

struct PaperRun {
  Scenario scenario;
  RunResult result;
};

/// One run of the seed study: the same scenario with another seed (another current and another
/// ±15 % draw), no files written.
struct SeedRun {
  std::string scenario;
  ControllerKind controller;
  std::uint64_t seed;
  RunResult result;
  double N_rr_factor;  // the draw of the yaw quadratic damping (the cause of most divergences)
};

struct PaperResults {
  std::vector<PaperRun> runs;  // S1a, S1b, S2, S3 x asmc, smc, pd, at the files' seeds
  std::vector<SeedRun> sweep;  // S1b, S2, S3 x asmc, smc, pd x seeds 1..N
  int seeds = 0;
  const PaperRun& get(const std::string& scenario, ControllerKind controller) const;
};

/// Runs every scenario file `<dir>/{S1a,S1b,S2,S3}.yaml` with each controller, writing CSV and
/// JSON into out_dir (when not empty); then, when seeds > 0, the perturbed scenarios again for
/// seeds 1..seeds. `progress(label, fraction)` is called as runs advance.
PaperResults run_paper(const std::string& scenarios_dir, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress = {},
                       int seeds = 0);

/// The report: Table 3 and the observations, as plain text (Markdown tables).
std::string paper_report(const PaperResults& results);

/// The seed study run by run, as CSV (`remora paper` writes it to DIR/seed_study.csv): scenario,
/// controller, seed, N_rr_factor, completed (0/1), end_time and the indicators of Table 3,
/// every number with the digits to read it back exactly.
std::string seed_study_csv(const PaperResults& results);

/// One indicator of the paper's Table 3 (S3; units unstated, spec §7): how Remora computes it
/// from a run's indicators, and the paper's published values for ASMC, SMC, CTC-PD.
struct Table3Indicator {
  const char* label;
  double (*ours)(const IndicatorSummary&);
  std::array<double, 3> paper;  // in kControllerKinds order
};
/// Table 3 as published: ∫‖τ‖ dt, ∫‖σ‖ dt, kurtosis of ‖τ‖.
extern const std::array<Table3Indicator, 3> kPaperTable3;

/// The paper's claims checked on our numbers, for tests and the report.
struct Table3Claims {
  bool computable;  // all three S3 runs completed
  bool asmc_smallest_sigma_integral;
  bool asmc_smallest_kurtosis;
  double effort_spread;  // (max - min) / min of int |tau| dt over the three controllers
};
Table3Claims check_table3(const std::array<const IndicatorSummary*, 3>& asmc_smc_pd);
Table3Claims check_table3(const PaperResults& results);

}  // namespace remora
