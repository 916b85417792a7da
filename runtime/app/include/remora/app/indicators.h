// The closed-loop indicators of a run, each described once: equations.md §7's indicators of the
// control effort and the sliding variable, then the errors, the gains and the perturbation. The
// run's JSON (`indicators`), runs.csv's columns, summary.json's groups, the report's tables and
// the campaign figures all take their keys, labels and values from here, so an indicator is
// added with one entry (and, to show it somewhere, its place in that list).
#pragma once

#include <array>
#include <string>

#include "remora/app/runner.h"

namespace remora {

/// One indicator: how the outputs name it and where a run holds it.
struct Indicator {
  /// The key of the run's JSON (under `indicators`), the column of runs.csv and the name in
  /// summary.json: one name everywhere.
  const char* key;
  /// Short, for figure titles and table headers: "∫‖τ‖ dt".
  const char* name;
  /// For the report's rows, without the unit: "kurtosis of ‖τ‖ (plain, normal = 3)".
  const char* label;
  /// "N s"; empty when it has none (or mixes units, as σ does).
  const char* unit;
  /// The axis title of a figure that draws it; empty while none does.
  const char* axis;
  /// The field of RunResult::indicators that holds it, or nullptr (then `run_field`).
  double IndicatorSummary::*summary_field;
  /// Otherwise, how a run holds it.
  double (*run_field)(const RunResult&);
  /// A column of runs.csv.
  bool in_runs_csv;
  /// summary.json describes it per controller and mode (over the completed runs).
  bool summarised;

  /// Its value in the run (NaN for an entry that names no field).
  double of(const RunResult& r) const {
    if (summary_field != nullptr) return r.indicators.*summary_field;
    return run_field != nullptr ? run_field(r) : IndicatorSummary::kNaN;
  }
  /// "label [unit]", or the label alone.
  std::string labelled() const;
};

// The indicators of equations.md §7 (RunResult::indicators), in the order of runs.csv; one per
// entry, its fields in Indicator's order.
// clang-format off
inline constexpr Indicator kTauNormIntegral{
    "int_tau_norm_dt", "∫‖τ‖ dt", "∫‖τ‖ dt", "N s", "∫‖τ‖ dt over the run [N s]",
    &IndicatorSummary::tau_norm_integral, nullptr, true, true};
inline constexpr Indicator kTauNormSquaredIntegral{
    "int_tau_norm_squared_dt", "∫‖τ‖² dt", "∫‖τ‖² dt", "N² s", "",
    &IndicatorSummary::tau_norm_squared_integral, nullptr, true, true};
inline constexpr Indicator kSigmaNormIntegral{
    "int_sigma_norm_dt", "∫‖σ‖ dt", "∫‖σ‖ dt", "", "∫‖σ‖ dt over the run (σ in m/s and rad/s)",
    &IndicatorSummary::sigma_norm_integral, nullptr, true, true};
inline constexpr Indicator kSigmaNormRms{
    "rms_sigma_norm", "RMS ‖σ‖", "RMS ‖σ‖", "", "", &IndicatorSummary::sigma_norm_rms, nullptr,
    true, true};
inline constexpr Indicator kTauNormKurtosis{
    "kurtosis_tau_norm_plain", "kurtosis of ‖τ‖", "kurtosis of ‖τ‖ (plain, normal = 3)", "",
    "kurtosis of ‖τ‖ (Pearson; 3 for a normal distribution)",
    &IndicatorSummary::tau_norm_kurtosis_pearson, nullptr, true, true};
inline constexpr Indicator kTauNormExcessKurtosis{
    "kurtosis_tau_norm_excess", "excess kurtosis of ‖τ‖", "excess kurtosis of ‖τ‖", "", "",
    &IndicatorSummary::tau_norm_kurtosis_excess, nullptr, true, false};
inline constexpr Indicator kTauTotalVariation{
    "tau_total_variation_per_second", "total variation of τ", "total variation of τ", "N/s", "",
    &IndicatorSummary::tau_total_variation_rate, nullptr, true, true};
inline constexpr Indicator kMaxCrossTrackError{
    "max_cross_track_error", "max cross-track error", "max cross-track error (to the route)",
    "m", "", &IndicatorSummary::max_cross_track_error, nullptr, true, true};
inline constexpr Indicator kMaxActiveLineDistance{
    "max_active_line_distance", "max distance to the active line",
    "max distance to the active segment's line", "m", "",
    &IndicatorSummary::max_active_line_distance, nullptr, false, false};

// The errors, the adaptive gain and the perturbation of the run (RunResult).
inline constexpr Indicator kFinalPositionError{
    "final_position_error", "final position error", "final position error", "m", "", nullptr,
    [](const RunResult& r) { return r.final_position_error; }, true, true};
inline constexpr Indicator kMaxPositionError{
    "max_position_error", "max position error", "max position error", "m", "", nullptr,
    [](const RunResult& r) { return r.max_position_error; }, true, true};
inline constexpr Indicator kDeltaMax{
    "delta_max", "max |Δ|", "max over the run of max_i |Δ_i|", "m/s², rad/s²", "", nullptr,
    [](const RunResult& r) { return r.delta_max; }, true, true};
inline constexpr Indicator kK11Peak{
    "K11_peak", "peak K_11", "peak K_11", "", "", nullptr,
    [](const RunResult& r) { return r.K11_peak; }, true, true};
inline constexpr Indicator kK11PeakTime{
    "K11_peak_time", "time of the peak K_11", "time of the peak K_11", "s", "", nullptr,
    [](const RunResult& r) { return r.K11_peak_time; }, true, false};
inline constexpr Indicator kDeltaMaxTime{
    "delta_max_time", "time of max |Δ|", "time of max |Δ|", "s", "", nullptr,
    [](const RunResult& r) { return r.delta_max_time; }, true, false};
inline constexpr Indicator kSigmaSettleTime{
    "sigma_settle_time", "σ settling time", "time after which max_i |σ_i| stays below 10 μ", "s",
    "", nullptr, [](const RunResult& r) { return r.sigma_settle_time; }, true, false};
inline constexpr Indicator kFinalX{"final_x", "final x", "final x", "m", "", nullptr,
                                   [](const RunResult& r) { return r.final_q(0); }, true, false};
inline constexpr Indicator kFinalY{"final_y", "final y", "final y", "m", "", nullptr,
                                   [](const RunResult& r) { return r.final_q(1); }, true, false};
inline constexpr Indicator kFinalZ{"final_z", "final z", "final z", "m", "", nullptr,
                                   [](const RunResult& r) { return r.final_q(2); }, true, false};
// clang-format on

/// Every indicator, in the order of runs.csv's columns (those in_runs_csv) and of the run's
/// JSON (those with a summary_field).
inline constexpr std::array<const Indicator*, 19> kIndicators = {&kTauNormIntegral,
                                                                 &kTauNormSquaredIntegral,
                                                                 &kSigmaNormIntegral,
                                                                 &kSigmaNormRms,
                                                                 &kTauNormKurtosis,
                                                                 &kTauNormExcessKurtosis,
                                                                 &kTauTotalVariation,
                                                                 &kMaxCrossTrackError,
                                                                 &kMaxActiveLineDistance,
                                                                 &kFinalPositionError,
                                                                 &kMaxPositionError,
                                                                 &kDeltaMax,
                                                                 &kK11Peak,
                                                                 &kK11PeakTime,
                                                                 &kDeltaMaxTime,
                                                                 &kSigmaSettleTime,
                                                                 &kFinalX,
                                                                 &kFinalY,
                                                                 &kFinalZ};

/// The paper's Table 3 (S3), in its order: ∫‖τ‖ dt, ∫‖σ‖ dt, kurtosis of ‖τ‖.
inline constexpr std::array<const Indicator*, 3> kTable3Indicators = {
    &kTauNormIntegral, &kSigmaNormIntegral, &kTauNormKurtosis};

/// What a campaign shows first of each group (its printed table, the report's campaign section,
/// the box plots) and compares pairwise: Table 3's indicators, the sliding variable first.
inline constexpr std::array<const Indicator*, 3> kCampaignHeadlineIndicators = {
    &kSigmaNormIntegral, &kTauNormIntegral, &kTauNormKurtosis};

}  // namespace remora
