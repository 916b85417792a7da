// The figures of a campaign folder (`remora campaign --plot`, `remora campaign-figures DIR`),
// drawn from its runs.csv and summary.json by gnuplot with the scripts of runtime/app/plots:
//   campaign_completion             completion rate per controller and mode, with the 95 %
//                                   Wilson interval of summary.json as error bars;
//   campaign_box_<indicator>        box plots over the completed runs per controller and mode
//                                   of int_sigma_norm_dt, int_tau_norm_dt and
//                                   kurtosis_tau_norm_plain: box from the first to the third
//                                   quartile, a line at the median, whiskers at p5 and p95
//                                   (type-7 quantiles, as summary.json), min and max as points
//                                   (written at the edge when far beyond the whiskers);
//   campaign_margin_<controller>    each run's outcome (marker and colour) against its damping
//                                   margin margin_min (the smallest over the compensated axes,
//                                   whose sign is predicted_divergence), y the time it ended.
// Each figure is an SVG and a PNG; beside each goes `<stem>.dat`, the numbers it draws (CSV).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/campaign_row.h"
#include "remora/app/figures.h"
#include "remora/app/indicators.h"

namespace remora {

/// The rows of a runs.csv file. Throws std::invalid_argument "PATH:LINE: what is wrong" (a
/// missing file or column, a row with another number of fields, a field that is not what its
/// column holds).
std::vector<CampaignRow> read_campaign_rows(const std::string& runs_csv_path);
/// The same from runs.csv's text (a campaign computed in memory); `where` names it in errors.
std::vector<CampaignRow> parse_campaign_rows(const std::string& runs_csv_text,
                                             const std::string& where);

/// One box of a box plot, or one bar of the completion figure: a controller in a mode.
struct FigureGroup {
  std::string controller, label;  // label: the mode as summary.json names it
  int kind = 0;                   // 1, 2, 3: ASMC, SMC, CTC-PD (the figures' colours)
  double x = 0.0;                 // position on the figures' x axis
  std::vector<const CampaignRow*> rows;
};

/// The mode labels of the rows (CampaignRow::mode_label), in the order they first appear.
std::vector<std::string> campaign_mode_labels(const std::vector<CampaignRow>& rows);
/// The controllers that have rows, in the paper's order (kControllerKinds).
std::vector<ControllerKind> campaign_controllers(const std::vector<CampaignRow>& rows);
/// The figures' groups: for each mode label in turn, each controller with rows in that mode. On the
/// x axis one slot per group, the first at 1, and a gap of half a slot between modes. The groups
/// point into `rows`.
std::vector<FigureGroup> campaign_groups(const std::vector<CampaignRow>& rows,
                                         const std::vector<std::string>& labels,
                                         const std::vector<ControllerKind>& kinds);
/// The x tick labels (gnuplot's `set xtics (...)` list): per group its controller's display name,
/// its mode when `several_modes`, and `count(group)` when given, lines joined by "\n".
std::string campaign_ticks(const std::vector<FigureGroup>& groups, bool several_modes,
                           const std::function<std::string(const FigureGroup&)>& count);
/// The finite values of box indicator `indicator` (kCampaignBoxIndicators) over the group's
/// completed runs, in increasing order.
std::vector<double> completed_values(const FigureGroup& group, std::size_t indicator);

/// A box plot's y range: the whiskers (p5, p95) over all groups, widened to the extremes up to 60 %
/// of the whiskers' span beyond them, padded by 8 %; the extremes further out get a gnuplot label
/// at the edge (`set label N "↑ max V" at X, Y center; `). Without a completed run, [0, 1] and
/// `empty`.
struct BoxPlotRange {
  double lo = 0.0, hi = 1.0;
  bool empty = true;
  std::string edge_labels;
};
BoxPlotRange box_plot_range(const std::vector<FigureGroup>& groups, std::size_t indicator);

/// The x range of the margin figures: every finite margin_min and 0 (the sign's boundary), padded
/// by 5 % of the span, at least 1e-3, on each side.
std::pair<double, double> margin_axis_range(const std::vector<CampaignRow>& rows);

/// The figures of a campaign folder, planned: the data files (name in the folder, CSV text) and
/// the gnuplot drawings that read them from the folder. Reads DIR/runs.csv, DIR/summary.json
/// (whose groups must count the same runs as runs.csv) and, for the titles, DIR/campaign.json
/// when present. Throws std::invalid_argument naming the file (and line or field).
struct CampaignFigurePlan {
  std::vector<std::pair<std::string, std::string>> data;  // (file name, text)
  std::vector<GnuplotFigure> figures;
};
CampaignFigurePlan plan_campaign_figures(const std::string& campaign_dir);

/// Writes the data files of the plan (each atomically) and draws its figures into the folder
/// with gnuplot (draw_with_gnuplot). Bad input throws as plan_campaign_figures, before anything
/// is written.
FigureReport make_campaign_figures(const std::string& campaign_dir, const std::string& plots_dir,
                                   const FigureProgress& progress = {});

}  // namespace remora
