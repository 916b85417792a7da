// `remora paper`: the paper's four scenarios for the three controllers, Table 3 ours beside the
// paper's, and the section-5 observations beside what we measure (equations.md §6–7), under both
// readings of the ±15 % (each parameter its own sign, one sign for all); and a campaign summary
// over many draws per scenario and reading (campaign.h).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/campaign.h"
#include "remora/app/reading.h"
#include "remora/app/runner.h"

namespace remora {

struct PaperRun {
  Scenario scenario;
  RunResult result;
};

/// per_parameter, uniform s = +1, uniform s = -1: the readings `remora paper` shows side by side.
inline constexpr std::array<Reading, 3> kPaperReadings = {
    {{UncertaintyParams::Mode::per_parameter, 0},
     {UncertaintyParams::Mode::uniform, 1},
     {UncertaintyParams::Mode::uniform, -1}}};

/// One campaign of `remora paper` (campaign.h): a scenario file's draws under one reading
/// (per_parameter; uniform runs each draw with s = +1 and s = -1), at the file's seed.
struct PaperCampaign {
  std::string scenario;  // "S1b", ...
  std::string file;      // the scenario file's name, "S1b.yaml"
  UncertaintyParams::Mode mode = UncertaintyParams::Mode::per_parameter;
  std::string dir;  // where runs.csv, summary.json and campaign.json are ("": not written)
  /// The law's damping feed-forward: the scenario file's (the paper's, nominal) in `campaigns`,
  /// kRepairedDampingFeedforward in `repaired`.
  DampingFeedforward damping_feedforward = DampingFeedforward::nominal;
  CampaignResult result;
};

/// The damping feed-forward of the report's repaired law (docs/campaign.md, "Damping
/// feed-forwards that cannot blow up", says why this one).
inline constexpr DampingFeedforward kRepairedDampingFeedforward = DampingFeedforward::reference;

/// One explanation of why the paper's figures show no divergence (docs/campaign.md, "The
/// paper's success, explained"): a reading of the ±15 %, the plant's integrator and the way the
/// current enters the plant, each the scenario files' unless the explanation changes it.
struct Explanation {
  const char* name;  // "none", "one-sign reading", ... (the report's row)
  const char* slug;  // its campaigns' folder: out/campaign/<scenario>/explained_<slug>
  Reading reading;   // uniform: the seed runs with s = +1, the campaigns with both signs
  Integrator integrator;
  CurrentCoupling coupling;
};
/// The explanations `remora paper` measures: none (per_parameter, exponential RK4, eq. 29 as
/// written), each of the three alone, and their combinations.
inline constexpr std::array<Explanation, 7> kPaperExplanations = {{
    {"none",
     "none",
     {UncertaintyParams::Mode::per_parameter, 0},
     Integrator::exponential,
     CurrentCoupling::relative},
    {"one-sign reading",
     "one_sign",
     {UncertaintyParams::Mode::uniform, 1},
     Integrator::exponential,
     CurrentCoupling::relative},
    {"fixed-step solver",
     "fixed_rk4",
     {UncertaintyParams::Mode::per_parameter, 0},
     Integrator::fixed_rk4,
     CurrentCoupling::relative},
    {"damping-only current",
     "damping_only",
     {UncertaintyParams::Mode::per_parameter, 0},
     Integrator::exponential,
     CurrentCoupling::damping_only},
    {"fixed-step solver + damping-only current",
     "fixed_rk4_damping_only",
     {UncertaintyParams::Mode::per_parameter, 0},
     Integrator::fixed_rk4,
     CurrentCoupling::damping_only},
    {"one-sign reading + damping-only current",
     "one_sign_damping_only",
     {UncertaintyParams::Mode::uniform, 1},
     Integrator::exponential,
     CurrentCoupling::damping_only},
    {"all three",
     "all",
     {UncertaintyParams::Mode::uniform, 1},
     Integrator::fixed_rk4,
     CurrentCoupling::damping_only},
}};

/// An explanation measured: its runs at the files' seeds and its campaigns.
struct PaperExplanation {
  Explanation explanation;
  /// S1a (ASMC: the reference of S1b's deviation), then S1b, S2, S3 x asmc, smc, pd.
  std::vector<PaperRun> runs;
  /// S1b, S2, S3 over PaperResults::explanation_draws draws (none when 0).
  std::vector<PaperCampaign> campaigns;
  /// The run of `scenario` and `controller` (S1a: ASMC's).
  const PaperRun& get(const std::string& scenario, ControllerKind controller) const;
};

/// `remora paper --explanation-draws`, unless told: this many draws per explanation and
/// scenario, or `draws` if fewer.
inline constexpr long kDefaultPaperExplanationDraws = 32;
/// The explanations' draws: `explanation_draws`, or for -1 kDefaultPaperExplanationDraws or
/// `draws` if fewer. Throws std::invalid_argument naming --explanation-draws outside [0,
/// kMaxPaperDraws] (and not -1).
long paper_explanation_draws(long draws, long explanation_draws);

struct PaperResults {
  /// S1a, S1b, S2, S3 x asmc, smc, pd at the files' seeds in the files' own reading (as shipped:
  /// uniform, s = +1, under which the paper's law completes); their CSV and JSON are written,
  /// and Figures 5-15 are drawn from them.
  std::vector<PaperRun> runs;
  /// The scenarios with a parameter draw (S1b, S2, S3) x every other reading of kPaperReadings
  /// x asmc, smc, pd, at the files' seeds. The per_parameter ones' CSV and JSON are written as
  /// <name>_<controller>_per_parameter (the divergence figure); the others' are not.
  std::vector<PaperRun> other_runs;
  /// S1b, S2, S3 x per_parameter (draws > 0), uniform (uniform_draws > 0).
  std::vector<PaperCampaign> campaigns;
  /// The per_parameter campaigns again, on the same draws, under the repaired law.
  std::vector<PaperCampaign> repaired;
  /// kPaperExplanations, in that order (empty when not asked for).
  std::vector<PaperExplanation> explanations;
  long draws = 0;              // per_parameter: a parameter draw and a current each
  long uniform_draws = 0;      // uniform: a current each, run with s = +1 and s = -1
  long explanation_draws = 0;  // per explanation and scenario
  /// The run at the files' seed in the files' reading.
  const PaperRun& get(const std::string& scenario, ControllerKind controller) const;
  /// The run at the files' seed under `reading` (S1a, which has no draw: its only run).
  const PaperRun& get(const std::string& scenario, ControllerKind controller,
                      const Reading& reading) const;
  /// The files' reading (S3's), then the other readings of kPaperReadings: the report's order.
  std::vector<Reading> readings() const;
};

/// The reading a run was simulated under (uniform: with the sign it drew or was given).
Reading reading_of(const PaperRun& run);
/// Same mode, and for uniform the same sign.
bool same_reading(const Reading& a, const Reading& b);

/// `remora paper --draws`, `--uniform-draws`: the largest number of draws per campaign.
inline constexpr long kMaxPaperDraws = 100000000;
/// `remora paper`'s uniform campaigns, unless told: this many draws, or `draws` if fewer. Under
/// `uniform` the parameters are fixed by the sign, so its draws differ only by the current.
inline constexpr long kDefaultPaperUniformDraws = 32;
/// The uniform campaigns' draws: `uniform_draws`, or for -1 kDefaultPaperUniformDraws or
/// `draws` if fewer. Throws std::invalid_argument naming --uniform-draws outside [0,
/// kMaxPaperDraws] (and not -1).
long paper_uniform_draws(long draws, long uniform_draws);

/// The paper's scenario files `<dir>/{S1a,S1b,S2,S3}.yaml`, every one read and checked
/// (ScenarioFileError with FILE:LINE, before anything is run or written).
std::vector<Scenario> read_paper_scenarios(const std::string& scenarios_dir);

/// Runs every scenario file `<dir>/{S1a,S1b,S2,S3}.yaml` (read_paper_scenarios) with each
/// controller in the file's reading, writing CSV and JSON into out_dir (when not empty); the
/// perturbed ones again in each other reading of kPaperReadings (files for per_parameter only);
/// then per perturbed scenario a campaign of `draws` runs in the
/// per_parameter reading (none when 0) and one of `uniform_draws` in the uniform reading (each
/// with both signs; none when 0; -1: kDefaultPaperUniformDraws or `draws` if fewer), on every
/// core, whose runs.csv, summary.json
/// and campaign.json go to out_dir/campaign/<scenario>/<mode>/ (when out_dir is not empty) as
/// one output transaction per folder. `progress(label, fraction)` is called as runs advance
/// (from one thread at a time).
PaperResults run_paper(const std::string& scenarios_dir, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress = {},
                       long draws = 0, long uniform_draws = -1);
/// The same from scenarios already read (read_paper_scenarios); with `mat`, each run that writes
/// a CSV also writes its .mat in the same transaction (RunOptions::mat). With
/// `explanation_draws` >= 0 (-1: paper_explanation_draws' default, and none at all when
/// `draws` is 0), every explanation of kPaperExplanations is measured too
/// (run_paper_explanations).
PaperResults run_paper(const std::vector<Scenario>& scenarios, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress = {},
                       long draws = 0, long uniform_draws = -1, bool mat = false,
                       std::optional<long> explanation_draws = std::nullopt);

/// Each explanation of kPaperExplanations on the paper's scenarios (read_paper_scenarios): the
/// runs at the files' seeds (no files) and, with draws > 0, a campaign of `draws` per perturbed
/// scenario, written (when out_dir is not empty) to out_dir/campaign/<scenario>/explained_<slug>/.
std::vector<PaperExplanation> run_paper_explanations(
    const std::vector<Scenario>& scenarios, const std::string& out_dir, long draws,
    const std::function<void(const std::string&, double)>& progress = {});

/// The report's parts, each Markdown with its own `##` heading: `summary`, one row per claim of
/// the paper's section 5 and Table 3 with the paper's statement, Remora's number at the files'
/// seed and over the campaign's draws (95 % intervals) and a verdict per reading; `table3`,
/// Table 3 under every reading with the claims on it; `observations`, section 5 beside what
/// Remora measures; `campaign`, the campaign summary (empty without campaigns); `runs`, every
/// run at the files' seeds.
struct PaperReportParts {
  std::string summary, table3, observations, campaign, runs;
  /// "The paper's success, explained": one row per explanation (empty without explanations).
  std::string explanations;
};
PaperReportParts paper_report_parts(const PaperResults& results);
/// The report's part "The paper's success, explained" (empty without explanations).
std::string paper_explanations_section(const PaperResults& results);
/// The parts in that order: `remora paper`'s paper.md.
std::string paper_report(const PaperResults& results);

/// One indicator of the paper's Table 3 (S3; units unstated, equations.md §7): how Remora computes
/// it from a run's indicators, and the paper's published values for ASMC, SMC, CTC-PD.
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
struct CampaignRow;  // campaign_figures.h
/// Table 3's indicators of ASMC, SMC and CTC-PD (kControllerKinds order) in each draw of
/// `rows` (one campaign's, one reading) where all three completed, by (run, sign).
std::vector<std::array<IndicatorSummary, 3>> completed_triples(
    const std::vector<CampaignRow>& rows);
/// On the S3 runs at the files' seed, in the files' reading or under `reading`.
Table3Claims check_table3(const PaperResults& results);
Table3Claims check_table3(const PaperResults& results, const Reading& reading);

}  // namespace remora
