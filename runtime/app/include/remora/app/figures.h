// The paper's figures (Figures 5–15) drawn from the run CSV files by gnuplot, with the
// scripts kept in runtime/app/plots/. Each figure is one SVG and one PNG file in the output folder.
// Without gnuplot on PATH nothing is drawn and the report says why; the data stay in place.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/paper.h"
#include "remora/app/runner.h"
#include "remora/app/scenario.h"
#include "remora/app/time_series.h"

namespace remora {

/// One figure: `<stem>.svg` and `<stem>.png` in the output folder.
struct Figure {
  std::string stem;     // file name without extension, e.g. "S3_asmc_velocity_linear"
  std::string section;  // what the report groups it under, e.g. "S3 — path following (ASMC)"
  std::string caption;  // what it shows, in a sentence
  std::string paper;    // the paper's figure it corresponds to, e.g. "Figure 10a"; may be empty
};

struct FigureReport {
  bool made = false;                    // every planned figure was drawn
  std::string skipped_reason;           // why some or all figures are missing (empty when made)
  std::vector<std::string> files;       // paths of the files written: SVG and PNG of each figure
  std::vector<Figure> figures;          // the figures drawn, in the report's order
  std::vector<std::string> data_files;  // derived data written for the figures (waypoints)
};

/// Called as figures are drawn: label ("figures") and the fraction done in [0, 1].
using FigureProgress = std::function<void(const std::string&, double)>;

/// One gnuplot drawing: a script of runtime/app/plots run with its variables (gnuplot strings
/// and numbers, assigned with -e before the script), drawing `figure.stem`.svg and .png.
struct GnuplotFigure {
  Figure figure;
  std::string script;  // file name in plots_dir
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, double>> numbers;
};

/// Draws the figures with gnuplot, a few processes at a time, each killed after the timeout
/// (REMORA_GNUPLOT_TIMEOUT). Each figure is drawn under a temporary name, checked (PNG
/// signature, complete SVG) and renamed into place; a failed figure leaves no file, and without
/// gnuplot on PATH none is drawn and the report says why. `data_files` are listed in the report.
FigureReport draw_with_gnuplot(const std::vector<GnuplotFigure>& figures,
                               const std::string& out_dir, const std::string& plots_dir,
                               const FigureProgress& progress = {},
                               std::vector<std::string> data_files = {});

/// The absolute path of `program` found on the PATH environment variable, or "" when none.
std::string find_on_path(const std::string& program);

/// The section of the per_parameter divergence figure in `remora paper`'s report.
inline constexpr const char* kPerParameterFindingSection =
    "The per_parameter reading: the paper's law diverges";

/// All figures of `remora paper`: per run (every scenario and controller) the body linear and
/// angular velocities, horizontal and vertical thrusts, adaptive gains and |σ_i|; the 3-D
/// trajectory of S1a and S1b (Figure 7), the xy trajectory of S2 (Figure 9), and for S3 the
/// 3-D trajectories with the waypoints (Figure 13), ‖τ‖ (Figure 14) and ‖σ‖ (Figure 15) of the
/// three controllers; S1b's angular velocities at the files' seed in the per_parameter reading
/// (section kPerParameterFindingSection); and each campaign's figures (campaign_figures.h),
/// drawn into its folder, their stems relative to out_dir ("campaign/S1b/per_parameter/...").
/// `plots_dir` holds the gnuplot scripts (runtime/app/plots).
FigureReport make_paper_figures(const PaperResults& results, const std::string& out_dir,
                                const std::string& plots_dir, const FigureProgress& progress = {});

/// The figures of one run (`remora run --plot`): the six per-run figures, its 3-D trajectory
/// (with the waypoints of a route) and its xy trajectory. With `output`, the figures (and the
/// waypoints) are staged in it, to appear with the run's CSV and JSON at its commit; the
/// result's csv_path must then be where the CSV can be read now (its temporary).
FigureReport make_run_figures(const RunResult& result, const Scenario& scenario,
                              const std::string& out_dir, const std::string& plots_dir,
                              const FigureProgress& progress = {},
                              OutputTransaction* output = nullptr);

/// How long one gnuplot process may draw before it is killed and its figure reported missing
/// [s]; the environment variable REMORA_GNUPLOT_TIMEOUT (seconds) replaces it.
inline constexpr double kDefaultGnuplotTimeout = 60.0;

}  // namespace remora
