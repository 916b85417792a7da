// `remora campaign`: a Monte-Carlo campaign over parameter draws and currents, on all cores,
// resumable, in deterministic shards that `remora campaign-merge` combines.
//
// Run i (0-based) of a campaign of seed S has the run seed derived_seed(derived_seed(S, 3), i),
// from which Scenario::set_seed derives its current's and its draw's seeds: it depends on S and
// i only, and every controller meets the same draw and current (paired). In the `uniform` mode
// each run is simulated with s = +1 and with s = -1, unless the scenario file's reading is uniform
// with a sign (and no --uncertainty replaces it): then with that sign only. Shard K/N (1 <= K <= N) runs the indices i
// with i mod N = K - 1.
//
// Files in the output folder DIR:
//   campaign.json  what the campaign is (scenario and its SHA-256, seed, runs, mode, signs,
//                  controllers, version, shard): --resume and campaign-merge check it;
//   runs.csv       one row per run x sign x controller (campaign_columns). Rows are appended as
//                  runs finish, each with one write, so a killed campaign leaves whole rows; at
//                  the end the file is rewritten sorted by (run, sign, controller), so the same
//                  campaign gives the same bytes whatever --jobs;
//   summary.json   per controller and mode: completion with its Wilson interval, the
//                  distribution of each indicator over completed runs, paired differences with
//                  bootstrap intervals, and how well the damping margin's sign predicts
//                  divergence. It is computed from runs.csv alone.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "remora/app/campaign_row.h"
#include "remora/app/campaign_summary.h"
#include "remora/app/reading.h"
#include "remora/app/scenario.h"

namespace remora {

/// The most runs a campaign takes (--runs) and the most worker threads (--jobs; 0: every core).
inline constexpr long kMaxCampaignRuns = 100000000;
inline constexpr int kMaxCampaignJobs = 1024;

struct CampaignOptions {
  std::string scenario_file;
  long runs = 100;
  std::vector<ControllerKind> controllers{kControllerKinds.begin(), kControllerKinds.end()};
  /// Default: the scenario's reading (its mode and, for uniform, its sign); given, it replaces
  /// both (uniform then runs s = +1 and s = -1).
  std::optional<UncertaintyParams::Mode> mode;
  std::optional<std::uint64_t> seed;  // default: the scenario's
  /// Default: the scenario's controller.damping_feedforward; given, it replaces it (and
  /// campaign.json records it as `damping_feedforward`).
  std::optional<DampingFeedforward> damping_feedforward;
  /// Likewise for the scenario's plant_integrator, current.coupling and
  /// controller.current_feedforward (campaign.json records each one given under its field's
  /// name: `plant_integrator`, `current_coupling`, `current_feedforward`).
  std::optional<Integrator> plant_integrator;
  std::optional<CurrentCoupling> current_coupling;
  std::optional<CurrentFeedforward> current_feedforward;
  /// Each run stops at its early warning (`--stop-on-warning`; RunOptions::stop_on_warning);
  /// campaign.json records `stop_on_warning` when set.
  bool stop_on_warning = false;
  int jobs = 0;  // worker threads; 0: every core
  /// Each worker runs several draws at once in SIMD lanes where the build and the processor
  /// have them (`--simd on`, closed_loop_lanes.h); false: one at a time (`--simd off`, the
  /// reference). The rows are the same bit for bit either way.
  bool simd = true;
  int shard = 1, shards = 1;  // run only shard K of N
  bool resume = false;        // keep the whole rows of DIR/runs.csv and run only what is missing
  /// A folder that holds another campaign (campaign.json of other settings) is refused unless
  /// this is set (`--replace`); the same campaign again is always allowed.
  bool replace = false;
  std::string out_dir = "out/campaign";
  /// Called after each finished task with (done, total) from a worker thread; may be empty.
  std::function<void(long, long)> progress;
};

struct CampaignReport {
  std::string runs_csv, summary_json;  // paths
  std::string table;                   // the printed summary
  long tasks = 0, ran = 0, kept = 0;   // in this shard; run now; kept from a resumed file
};

/// The run seed of run i of a campaign of seed S (see the top of this file).
std::uint64_t campaign_run_seed(std::uint64_t campaign_seed, long run);

/// Runs (or resumes) a campaign. Throws ScenarioFileError / std::invalid_argument for bad input
/// (with the file and the field); a run that diverges is a row, never an exception.
CampaignReport run_campaign(const CampaignOptions& options);

/// A whole campaign computed in memory: the bytes run_campaign writes for the same options as
/// runs.csv, summary.json and campaign.json (shard 1/1), and the printed table. Writes no file;
/// the caller stores them (`remora paper` does, as one output transaction). Throws as
/// run_campaign, and std::invalid_argument for a shard or --resume.
struct CampaignResult {
  std::string runs_csv, summary_json, campaign_json, table;
  long tasks = 0;  // rows
  /// The same as typed values, for the caller in this process: runs.csv's rows (in its order,
  /// each with its line in the file) and summary.json's summary.
  std::vector<CampaignRow> rows;
  CampaignSummary summary;
};
CampaignResult compute_campaign(const CampaignOptions& options);

/// A shard "K/N" as `--shard` and campaign.json's `shard` spell it: two decimal integers with
/// 1 <= K <= N, nothing before, between or after them; no value that does not fit an int.
struct Shard {
  int k = 1, n = 1;
};
std::optional<Shard> parse_shard(const std::string& text);

/// What --resume and campaign-merge read of a campaign folder `dir`, from its files' text (the
/// fuzzing targets' entry): campaign.json (a JSON object of the fields a campaign writes), the
/// plan of its shard, the whole rows of runs.csv that fit the plan (the header's columns taken
/// as given; an empty `runs_csv` is a folder without one), and their summary. Returns the number
/// of rows kept; throws std::invalid_argument
/// naming the file with its line, column or field for everything a campaign refuses.
std::size_t check_campaign_folder_text(const std::string& campaign_json,
                                       const std::string& runs_csv, const std::string& dir);

/// Combines the folders of the N shards of one campaign into `out_dir`: the same runs.csv,
/// summary.json and campaign.json as the unsharded campaign. Throws std::invalid_argument
/// naming the folder when they are of different campaigns, a shard is missing or repeated, or
/// a row is missing or duplicated.
CampaignReport merge_campaigns(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace remora
