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
#include <limits>
#include <map>
#include <string>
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
