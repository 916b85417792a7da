// Figures and report of `remora paper`: every figure file exists as a valid SVG and PNG
// of plausible size and names its scenario, controller and seed; the data drawn hold the series
// they claim; report.html references only files in its folder and holds Table 3 for the three
// controllers; without gnuplot on PATH the run still succeeds and says why figures are missing;
// progress shows on a terminal only.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_command.h"
#include "remora/app/figures.h"
#include "remora/app/paper.h"
#include "remora/app/progress.h"
#include "remora/app/report.h"
#include "remora/app/scenario.h"
#include "remora/io/csv.h"

namespace fs = std::filesystem;
using remora::test::read_file;
using remora::test::run_command;
using remora::test::ScratchDir;

namespace {

const fs::path kScenarios = fs::path(REMORA_SOURCE_DIR) / "runtime/app/scenarios";
const std::vector<std::string> kScenarioNames = {"S1a", "S1b", "S2", "S3"};
const std::vector<std::string> kControllers = {"asmc", "smc", "pd"};
const std::vector<std::string> kRunFigures = {"velocity_linear",
                                              "velocity_angular",
                                              "thrusts_horizontal",
                                              "thrusts_vertical",
                                              "gains",
                                              "sigma"};
const std::vector<std::string> kComparisonFigures = {"S1_asmc_trajectory_3d", "S2_trajectory_xy",
                                                     "S3_trajectory_3d", "S3_tau_norm",
                                                     "S3_sigma_norm"};
// "Plausible size": an empty gnuplot plot is already about this big.
constexpr std::uintmax_t kMinPngBytes = std::uintmax_t{5} * 1024;
constexpr std::uintmax_t kMinSvgBytes = std::uintmax_t{2} * 1024;
// Position values in the CSV are written with 9 significant digits.
constexpr double kCsvTolerance = 1e-6;
// The campaign draws of the shared `remora paper` run.
constexpr int kDraws = 2;

std::string controller_title(const std::string& c) {
  return c == "asmc" ? "ASMC" : c == "smc" ? "SMC" : "CTC-PD";
}

/// A CSV file as named columns of numbers.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
  }
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (csv.header.empty()) {
      csv.header = cells;
      continue;
    }
    std::vector<double> row;
    row.reserve(cells.size());
    for (const std::string& c : cells) row.push_back(std::stod(c));
    csv.rows.push_back(row);
  }
  return csv;
}

bool is_png(const fs::path& p) {
  const std::string s = read_file(p);
  return s.size() >= 8 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

bool is_svg(const fs::path& p) {
  const std::string s = read_file(p);
  return (s.rfind("<?xml", 0) == 0 || s.rfind("<svg", 0) == 0) &&
         s.find("</svg>") != std::string::npos;
}

/// What the shared output of `remora paper` depends on: the program, the gnuplot scripts, the
/// scenarios, this test program, and whether gnuplot is there.
std::string inputs_key(bool have_gnuplot) {
  std::string key = have_gnuplot ? "gnuplot\n" : "no gnuplot\n";
  std::vector<fs::path> files = {REMORA_EXE, fs::read_symlink("/proc/self/exe")};
  for (const char* dir : {"runtime/app/plots", "runtime/app/scenarios"})
    for (const auto& e : fs::directory_iterator(fs::path(REMORA_SOURCE_DIR) / dir))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files)
    key += f.string() + " " + std::to_string(fs::file_size(f)) + " " +
           std::to_string(fs::last_write_time(f).time_since_epoch().count()) + "\n";
  return key;
}

/// `remora paper --draws 2` once for this test program (2 campaign draws per scenario and
/// reading: small, so that the suite stays fast, also under the sanitizers). ctest runs each test in a process of its
/// own, so the processes share one output folder in the build tree, made under a file lock by
/// the first and reused while nothing it depends on has changed (inputs_key).
class PaperFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path base = fs::path(REMORA_BINARY_DIR) / "tests";
    out_ = base / "test_figures paper out";  // a space: quoting must hold
    have_gnuplot_ = !remora::find_on_path("gnuplot").empty();
    const int lock = ::open((base / "test_figures.lock").c_str(), O_CREAT | O_RDWR, 0644);
    ASSERT_GE(lock, 0);
    ASSERT_EQ(::flock(lock, LOCK_EX), 0);
    const std::string key = inputs_key(have_gnuplot_);
    const fs::path stamp = out_ / ".inputs", log_dir = base / "test_figures.log";
    if (!fs::exists(stamp) || read_file(stamp) != key) {
      fs::remove_all(out_);
      fs::create_directories(log_dir);
      const auto r = run_command(std::string("'") + REMORA_EXE + "' paper --draws " +
                                     std::to_string(kDraws) + " --out '" + out_.string() + "'",
                                 log_dir);
      remora::test::write_file(log_dir / "status", std::to_string(r.status));
      if (r.status == 0) remora::test::write_file(stamp, key);
    }
    status_ = std::stoi(read_file(log_dir / "status"));
    out_text_ = read_file(log_dir / "stdout.txt");
    err_text_ = read_file(log_dir / "stderr.txt");
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }
  void SetUp() override {
    if (!have_gnuplot_) GTEST_SKIP() << "gnuplot is not installed (.ci/install-deps installs it)";
    ASSERT_EQ(status_, 0) << err_text_;
  }
  static fs::path out_;
  static bool have_gnuplot_;
  static int status_;
  static std::string out_text_, err_text_;
};
fs::path PaperFigures::out_;
bool PaperFigures::have_gnuplot_ = false;
int PaperFigures::status_ = -1;
std::string PaperFigures::out_text_, PaperFigures::err_text_;

TEST_F(PaperFigures, EveryFigureIsAValidSvgAndPngOfPlausibleSize) {
  std::vector<std::string> stems = kComparisonFigures;
  for (const auto& s : kScenarioNames)
    for (const auto& c : kControllers)
      for (const auto& f : kRunFigures) stems.push_back(s + "_" + c + "_" + f);
  ASSERT_EQ(stems.size(), 77u);
  // The disturbance beside ASMC's runs, the route from above, the heading against the LOS one.
  for (const char* extra :
       {"S1b_asmc_current", "S2_asmc_current", "S3_asmc_current", "S3_asmc_heading", "S3_route_xy"})
    stems.emplace_back(extra);
  stems.emplace_back("S1b_asmc_per_parameter_velocity_angular");  // the per_parameter finding
  // Each campaign's figures in its folder: completion, three box plots, a margin scatter per
  // controller.
  for (const char* scenario : {"S1b", "S2", "S3"})
    for (const char* mode : {"per_parameter", "uniform"})
      for (const char* f : {"campaign_completion", "campaign_box_int_sigma_norm_dt",
                            "campaign_box_int_tau_norm_dt", "campaign_box_kurtosis_tau_norm_plain",
                            "campaign_margin_asmc", "campaign_margin_smc", "campaign_margin_pd"})
        stems.push_back(std::string("campaign/") + scenario + "/" + mode + "/" + f);
  ASSERT_EQ(stems.size(), 83u + 6u * 7u);
  for (const std::string& stem : stems) {
    const fs::path svg = out_ / (stem + ".svg"), png = out_ / (stem + ".png");
    ASSERT_TRUE(fs::exists(svg)) << svg;
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_TRUE(is_png(png)) << png;
    EXPECT_TRUE(is_svg(svg)) << svg;
    EXPECT_GT(fs::file_size(png), kMinPngBytes) << png;
    EXPECT_GT(fs::file_size(svg), kMinSvgBytes) << svg;
  }
  EXPECT_NE(out_text_.find("drew 125 figures"), std::string::npos) << out_text_;
  for (const auto& entry : fs::directory_iterator(out_))
    EXPECT_TRUE(entry.path().filename().string()[0] != '.' || entry.path().filename() == ".inputs")
        << "a temporary file was left behind: " << entry.path();
}

TEST_F(PaperFigures, TitlesNameScenarioControllerAndSeed) {
  for (const auto& s : kScenarioNames)
    for (const auto& c : kControllers)
      for (const auto& f : kRunFigures) {
        const std::string svg = read_file(out_ / (s + "_" + c + "_" + f + ".svg"));
        EXPECT_NE(svg.find(s + " · " + controller_title(c) + " · seed 2019"), std::string::npos)
            << s << " " << c << " " << f;
      }
  const std::string tau = read_file(out_ / "S3_tau_norm.svg");
  for (const char* name : {"ASMC", "SMC", "CTC-PD", "seed 2019", "[N]"})
    EXPECT_NE(tau.find(name), std::string::npos) << name;
}

// The figures a reader of this paper expects beside Figures 5-15: the current, S3 from above
// with the LOS spheres, and the heading against the LOS heading.
TEST_F(PaperFigures, TheDisturbanceTheRouteFromAboveAndTheHeadingAreDrawn) {
  for (const char* s : {"S1b", "S2", "S3"}) {
    const std::string svg = read_file(out_ / (std::string(s) + "_asmc_current.svg"));
    for (const char* text :
         {" · ASMC · seed 2019 — water current", "current speed", "current direction", "direction"})
      EXPECT_NE(svg.find(text), std::string::npos) << s << ": " << text;
  }
  EXPECT_FALSE(fs::exists(out_ / "S1a_asmc_current.svg")) << "S1a has no current";
  const std::string route = read_file(out_ / "S3_route_xy.svg");
  for (const char* text : {"the route from above", "LOS sphere (R = 1 m)", "route (waypoints)",
                           "ASMC", "SMC", "CTC-PD"})
    EXPECT_NE(route.find(text), std::string::npos) << text;
  const std::string heading = read_file(out_ / "S3_asmc_heading.svg");
  for (const char* text : {"heading and LOS heading", "heading [deg]", "active waypoint"})
    EXPECT_NE(heading.find(text), std::string::npos) << text;
  // Each sits in the report beside its run's figures.
  const std::string md = read_file(out_ / "report.md");
  const auto figures = md.find("## Figures 5–15");
  const auto finding = md.find("## The per_parameter reading");
  for (const char* stem : {"S3_asmc_current.png", "S3_asmc_heading.png", "S3_route_xy.png"}) {
    const auto at = md.find(std::string("](") + stem + ")");
    EXPECT_TRUE(at != std::string::npos && at > figures && at < finding) << stem;
  }
}

TEST_F(PaperFigures, LegendsAndAxesNameTheSeries) {
  const std::string v = read_file(out_ / "S1a_asmc_velocity_linear.svg");
  for (const char* s : {"u (surge)", "v (sway)", "w (heave)", "t [s]", "[m/s]"})
    EXPECT_NE(v.find(s), std::string::npos) << s;
  const std::string sigma = read_file(out_ / "S1a_asmc_sigma.svg");
  EXPECT_NE(sigma.find("μ = 0.01"), std::string::npos);
  const std::string traj = read_file(out_ / "S3_trajectory_3d.svg");
  for (const char* s : {"route (waypoints)", "WP1", "WP5", "x (north) [m]", "z (down) [m]"})
    EXPECT_NE(traj.find(s), std::string::npos) << s;
}

TEST_F(PaperFigures, WaypointDataHoldTheRouteOfS3) {
  const remora::Scenario s3 = remora::read_scenario_file((kScenarios / "S3.yaml").string());
  ASSERT_TRUE(s3.route.has_value());
  const Csv wp = read_csv(out_ / "S3_waypoints.dat");
  ASSERT_EQ(wp.header, (std::vector<std::string>{"x", "y", "z", "V"}));
  ASSERT_EQ(wp.rows.size(), s3.route.value().waypoints.size());
  ASSERT_EQ(wp.rows.size(), 5u);
  for (std::size_t i = 0; i < wp.rows.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(wp.rows[i][static_cast<std::size_t>(k)],
                       s3.route.value().waypoints[i].position_w(k));
    EXPECT_DOUBLE_EQ(wp.rows[i][3], s3.route.value().waypoints[i].speed);
  }
}

// The trajectory figures draw the x, y, z columns of each run's CSV: they start at the scenario's
// initial position (the origin), and end where the run ended. Whether that is at the last
// waypoint depends on the run: at the files' seed the ±15 % draw lowers the yaw damping and the
// runs may diverge early, so the test checks what the data hold, and checks "ends near the last
// waypoint" only for a run whose summary says it finished the route.
TEST_F(PaperFigures, TrajectoryDataStartAtTheOriginAndEndWhereTheRunEnded) {
  const remora::Scenario s3 = remora::read_scenario_file((kScenarios / "S3.yaml").string());
  for (const auto& s : kScenarioNames)
    for (const auto& c : kControllers) {
      const Csv csv = read_csv(out_ / (s + "_" + c + ".csv"));
      const std::size_t x = csv.column("x"), t = csv.column("t");
      ASSERT_LT(x + 2, csv.header.size());
      ASSERT_FALSE(csv.rows.empty()) << s << " " << c;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(csv.rows.front()[x + static_cast<std::size_t>(k)], 0.0);
      const auto summary = nlohmann::json::parse(read_file(out_ / (s + "_" + c + ".json")));
      const double end_time = summary["end_time"].get<double>();
      EXPECT_GE(csv.rows.back()[t], end_time - 0.01 - 1e-9) << "the data reach the run's end";
      if (s != "S3") continue;
      const Eigen::Vector3d last(csv.rows.back()[x], csv.rows.back()[x + 1],
                                 csv.rows.back()[x + 2]);
      const double to_go = (last - s3.route.value().waypoints.back().position_w).norm();
      if (summary["route"]["finished"].get<bool>())
        EXPECT_LT(to_go, s3.route.value().los.radius + 0.5) << c << " finished the route";
      else
        std::printf(
            "[ note ] S3 %s did not finish the route (ended at t = %.3g s, %.3g m from the "
            "last waypoint)\n",
            c.c_str(), end_time, to_go);
      EXPECT_NEAR(to_go, summary["route"]["distance_to_last_waypoint"].get<double>(),
                  0.05 + kCsvTolerance)
          << "the figure's data end where the summary says the run ended";
    }
}

TEST_F(PaperFigures, ReportReferencesOnlyFilesInItsFolder) {
  const std::string html = read_file(out_ / "report.html");
  ASSERT_FALSE(html.empty());
  const std::regex ref("(src|href)=\"([^\"]*)\"");
  std::set<std::string> refs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator();
       ++it)
    refs.insert((*it)[2].str());
  EXPECT_GT(refs.size(), 150u) << "125 figures (PNG and SVG), the data, paper.md";
  for (const std::string& r : refs) {
    EXPECT_NE(r.front(), '/') << "not a relative path: " << r;
    EXPECT_EQ(r.find(".."), std::string::npos) << "not inside DIR: " << r;
    EXPECT_EQ(r.find(':'), std::string::npos) << "not a relative file name: " << r;
    EXPECT_TRUE(fs::exists(out_ / r)) << r;
  }
  // report.md: every Markdown link and image names a file in DIR too.
  const std::string md = read_file(out_ / "report.md");
  const std::regex link("\\]\\(([^)]*)\\)");
  int links = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), link); it != std::sregex_iterator();
       ++it, ++links)
    EXPECT_TRUE(fs::exists(out_ / (*it)[1].str())) << (*it)[1].str();
  EXPECT_GT(links, 150);
}

TEST_F(PaperFigures, ReportHoldsTable3ForTheThreeControllersAndTheCommand) {
  const std::string html = read_file(out_ / "report.html");
  const auto table3 = html.find("Table 3 — S3");
  ASSERT_NE(table3, std::string::npos);
  const auto table = html.find("<table>", table3);
  const auto header_end = html.find("</thead>", table);
  ASSERT_NE(header_end, std::string::npos);
  const std::string header = html.substr(table, header_end - table);
  for (const char* c : {"<th>ASMC</th>", "<th>SMC</th>", "<th>CTC-PD</th>", "<th>paper ASMC</th>",
                        "<th>paper SMC</th>", "<th>paper CTC-PD</th>"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
  for (const char* paper : {"5.67e+08", "4.83e+06", "10.9"})
    EXPECT_NE(html.find(paper), std::string::npos) << "the paper's value " << paper;
  EXPECT_NE(html.find("paper --draws " + std::to_string(kDraws) + " --out"), std::string::npos)
      << "the command";
  EXPECT_NE(html.find("Seeds and the parameter draw"), std::string::npos);
  EXPECT_NE(html.find("N_rr"), std::string::npos) << "the parameter draw";
  const std::string md = read_file(out_ / "report.md");
  const std::string t3_header =
      "| indicator | reading | ASMC | SMC | CTC-PD | paper ASMC | paper SMC | paper CTC-PD |";
  const auto first = md.find(t3_header);
  ASSERT_NE(first, std::string::npos);
  EXPECT_EQ(md.find(t3_header, first + 1), std::string::npos) << "Table 3 once";
  // The order a reader asks: the claims checked, the paper's figures, the per_parameter
  // finding, Table 3, the campaigns; every run at the end.
  std::vector<std::size_t> at;
  for (const char* heading :
       {"## The paper's claims, checked", "## Figures 5–15: the paper's experiment",
        "## The per_parameter reading: the paper's law diverges", "## Table 3 — S3",
        "## Campaign: ", "### Campaign box plots", "## Every run at the scenario files' seeds"}) {
    at.push_back(md.find(heading));
    EXPECT_NE(at.back(), std::string::npos) << heading;
  }
  EXPECT_TRUE(std::is_sorted(at.begin(), at.end())) << "the report's sections in order";
  for (const char* reading : {"| per_parameter |", "| uniform, s = +1 |", "| uniform, s = −1 |"})
    EXPECT_NE(md.find("| ∫‖σ‖ dt " + std::string(reading)), std::string::npos) << reading;
  for (const char* folder : {"`campaign/S1b/per_parameter/`", "`campaign/S3/uniform/`"})
    EXPECT_NE(md.find(folder), std::string::npos) << "the Data section names " << folder;
  EXPECT_NE(md.find("Section 5 observations"), std::string::npos) << "paper_report() inside";
}

/// The trimmed cells of a Markdown table row ("| a | b |"); `\|` is a bar inside a cell.
std::vector<std::string> md_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

/// The rows of `markdown` whose first cells are `first` (e.g. {"S3", "uniform, s = +1"}).
std::vector<std::vector<std::string>> md_rows(const std::string& markdown,
                                              const std::vector<std::string>& first) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '|') continue;
    const std::vector<std::string> cells = md_cells(line);
    if (cells.size() >= first.size() && std::equal(first.begin(), first.end(), cells.begin()))
      rows.push_back(cells);
  }
  return rows;
}

std::string g4(double v) {  // printf's %.4g, independently of the program's fmt
  char text[64];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// Table 3 at the files' seed under per_parameter and under uniform with s = +1 and s = -1,
// each with the paper's values beside it; the uniform readings are other plants, other numbers.
TEST_F(PaperFigures, Table3ShowsTheUniformReadingBesideThePerParameterOne) {
  const std::string md = read_file(out_ / "paper.md");
  ASSERT_NE(md.find("| indicator | reading | ASMC | SMC | CTC-PD | paper ASMC | paper SMC | "
                    "paper CTC-PD |"),
            std::string::npos);
  std::map<std::string, std::vector<std::string>> sigma;
  for (const char* reading : {"per_parameter", "uniform, s = +1", "uniform, s = −1"}) {
    const auto rows = md_rows(md, {"∫‖σ‖ dt", reading});
    ASSERT_EQ(rows.size(), 1u) << reading;
    ASSERT_EQ(rows[0].size(), 8u) << reading;
    EXPECT_EQ(rows[0][6], "4.83e+06") << "the paper's SMC value beside " << reading;
    sigma[reading] = {rows[0].begin() + 2, rows[0].begin() + 5};
    ASSERT_EQ(md_rows(md, {"outcome", reading}).size(), 1u) << reading;
  }
  EXPECT_NE(sigma["uniform, s = +1"], sigma["per_parameter"]);
  EXPECT_NE(sigma["uniform, s = −1"], sigma["per_parameter"]);
  EXPECT_NE(sigma["uniform, s = +1"], sigma["uniform, s = −1"]);
  for (const auto& [reading, cells] : sigma) {
    if (reading == "per_parameter") continue;
    for (const std::string& c : cells) EXPECT_NO_THROW(std::stod(c)) << reading << ": " << c;
  }
  // The section-5 observations: one column per reading.
  ASSERT_NE(md.find("| scenario | the paper | uniform, s = +1 | per_parameter | uniform, s = −1 |"),
            std::string::npos);
  for (const char* scenario : {"S1a", "S1b", "S2"}) {
    const auto rows = md_rows(md, {scenario});
    ASSERT_FALSE(rows.empty()) << scenario;
    EXPECT_EQ(rows[0].size(), 5u) << scenario << ": a bar in a cell must be escaped";
  }
  for (const char* claims : {"- per_parameter: ", "- uniform, s = +1: ", "- uniform, s = −1: "})
    EXPECT_NE(md.find(claims), std::string::npos) << claims;
}

const std::vector<std::string> kCampaignScenarios = {"S1b", "S2", "S3"};
const std::vector<std::string> kCampaignModes = {"per_parameter", "uniform"};

// --draws N: N draws per perturbed scenario and reading, each campaign in its own folder with
// its rows, its identity and its summary, nothing else left there.
TEST_F(PaperFigures, CampaignHonoursDrawsAndWritesEachFolderWhole) {
  const std::string md = read_file(out_ / "paper.md");
  EXPECT_NE(md.find("## Campaign: " + std::to_string(kDraws) + " draws per scenario and reading"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out_ / "campaign" / "S1a")) << "S1a has nothing to draw";
  for (const std::string& scenario : kCampaignScenarios)
    for (const std::string& mode : kCampaignModes) {
      const fs::path dir = out_ / "campaign" / scenario / mode;
      std::set<std::string> files;
      for (const auto& e : fs::directory_iterator(dir)) files.insert(e.path().filename().string());
      for (const char* f : {"campaign.json", "runs.csv", "summary.json", "campaign_completion.dat",
                            "campaign_completion.svg", "campaign_completion.png"})
        EXPECT_EQ(files.count(f), 1u) << dir << ": " << f;
      for (const std::string& f : files) {
        EXPECT_NE(f.front(), '.') << dir << ": a temporary left: " << f;
        const std::string ext = fs::path(f).extension().string();
        EXPECT_TRUE(ext == ".json" || ext == ".csv" || ext == ".dat" || ext == ".svg" ||
                    ext == ".png")
            << dir << ": " << f;
      }
      const auto id = nlohmann::json::parse(read_file(dir / "campaign.json"));
      EXPECT_EQ(id.at("runs").get<long>(), kDraws) << dir;
      EXPECT_EQ(id.at("mode").get<std::string>(), mode) << dir;
      EXPECT_EQ(id.at("scenario").get<std::string>(), scenario) << dir;
      const std::string csv = read_file(dir / "runs.csv");
      const long rows = static_cast<long>(std::count(csv.begin(), csv.end(), '\n')) - 1;
      EXPECT_EQ(rows, kDraws * 3 * (mode == "uniform" ? 2 : 1)) << dir << ": draws x signs x 3";
      const auto summary = nlohmann::json::parse(read_file(dir / "summary.json"));
      EXPECT_EQ(summary.at("rows").get<long>(), rows) << dir;
    }
}

// Every number of the campaign tables is summary.json's, as the table formats it.
TEST_F(PaperFigures, CampaignNumbersShownAreWhatSummaryJsonHolds) {
  const std::string paper = read_file(out_ / "paper.md");
  const auto section = paper.find("## Campaign");
  ASSERT_NE(section, std::string::npos);
  const std::string md = paper.substr(section, paper.find("## Every run", section) - section);
  const std::map<std::string, std::string> reading = {{"per_parameter", "per_parameter"},
                                                      {"uniform+", "uniform, s = +1"},
                                                      {"uniform-", "uniform, s = −1"}};
  int groups = 0, pairs = 0;
  for (const std::string& scenario : kCampaignScenarios)
    for (const std::string& mode : kCampaignModes) {
      const auto summary =
          nlohmann::json::parse(read_file(out_ / "campaign" / scenario / mode / "summary.json"));
      for (const auto& g : summary.at("groups")) {
        const std::string name = controller_title(g.at("controller").get<std::string>());
        const auto rows = md_rows(md, {scenario, reading.at(g.at("mode")), name});
        ASSERT_EQ(rows.size(), 1u) << scenario << " " << g.at("mode") << " " << name;
        const auto& cells = rows[0];
        ASSERT_EQ(cells.size(), 8u);
        const auto& ci = g.at("completion_rate_wilson95");
        char completed[128];
        std::snprintf(completed, sizeof completed, "%ld/%ld = %.1f %% [%.1f, %.1f]",
                      g.at("completed").get<long>(), g.at("runs").get<long>(),
                      100 * g.at("completion_rate").get<double>(), 100 * ci[0].get<double>(),
                      100 * ci[1].get<double>());
        EXPECT_EQ(cells[3], completed);
        EXPECT_EQ(g.at("runs").get<long>(), kDraws);
        const char* names[] = {"int_sigma_norm_dt", "int_tau_norm_dt", "kurtosis_tau_norm_plain"};
        for (std::size_t k = 0; k < 3; ++k) {
          const auto& d = g.at("indicators").at(names[k]);
          const std::string expected = d.at("n").get<long>() == 0
                                           ? "–"
                                           : g4(d.at("median").get<double>()) + " [" +
                                                 g4(d.at("p5").get<double>()) + ", " +
                                                 g4(d.at("p95").get<double>()) + "]";
          EXPECT_EQ(cells[4 + k], expected) << scenario << " " << name << " " << names[k];
        }
        ++groups;
      }
      for (const auto& p : summary.at("paired")) {
        const std::string other = controller_title(p.at("difference").get<std::string>().substr(5));
        const auto rows = md_rows(md, {scenario, reading.at(p.at("mode")), "ASMC − " + other});
        ASSERT_EQ(rows.size(), 1u) << scenario << " " << p.at("mode") << " " << other;
        EXPECT_EQ(rows[0][3], std::to_string(p.at("pairs").get<long>()));
        if (p.at("pairs").get<long>() == 0) continue;
        const auto& d = p.at("indicators").at("int_sigma_norm_dt");
        EXPECT_EQ(rows[0][4], g4(d.at("mean").get<double>()) + " [" +
                                  g4(d.at("bootstrap95")[0].get<double>()) + ", " +
                                  g4(d.at("bootstrap95")[1].get<double>()) + "]");
        ++pairs;
      }
    }
  EXPECT_EQ(groups, 3 * 3 * 3) << "(S1b, S2, S3) x (per_parameter, uniform+, uniform-) x 3";
  EXPECT_GT(pairs, 0);
}

// The numbers are re-measurable: `remora campaign` with the same draws writes the same bytes.
TEST_F(PaperFigures, CampaignFoldersAreWhatRemoraCampaignWrites) {
  ScratchDir scratch("figures-campaign-same");
  const fs::path dir = scratch.path() / "out";
  const auto r =
      run_command(std::string("'") + REMORA_EXE + "' campaign '" +
                      (kScenarios / "S1b.yaml").string() + "' --runs " + std::to_string(kDraws) +
                      " --uncertainty per_parameter --quiet --out '" + dir.string() + "'",
                  scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"runs.csv", "summary.json", "campaign.json"})
    EXPECT_EQ(read_file(dir / f), read_file(out_ / "campaign" / "S1b" / "per_parameter" / f)) << f;
}

// The repaired law (kRepairedDampingFeedforward, `reference`) on the per_parameter draws: the
// same rows as `remora campaign` of the scenario with that damping feed-forward, and the report's
// section gives each group's completion from its summary.
TEST_F(PaperFigures, TheRepairedLawRunsTheSameDrawsAndTheReportShowsIt) {
  ScratchDir scratch("figures-repaired");
  std::string s1b = read_file(kScenarios / "S1b.yaml");
  const std::string at = "\n  kind: asmc\n";
  ASSERT_NE(s1b.find(at), std::string::npos);
  s1b.replace(s1b.find(at), at.size(), at + "  damping_feedforward: reference\n");
  remora::test::write_file(scratch.path() / "S1b.yaml", s1b);
  const fs::path dir = scratch.path() / "out";
  const auto r = run_command(
      std::string("'") + REMORA_EXE + "' campaign '" + (scratch.path() / "S1b.yaml").string() +
          "' --runs " + std::to_string(kDraws) + " --uncertainty per_parameter --quiet --out '" +
          dir.string() + "'",
      scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path repaired = out_ / "campaign" / "S1b" / "per_parameter_reference";
  EXPECT_EQ(read_file(dir / "runs.csv"), read_file(repaired / "runs.csv"));
  EXPECT_NE(read_file(repaired / "campaign.json").find("\"damping_feedforward\": \"reference\""),
            std::string::npos);
  const std::string md = read_file(out_ / "paper.md");
  ASSERT_NE(md.find("\n## The repaired law on the per_parameter draws\n"), std::string::npos);
  const auto summary = nlohmann::json::parse(read_file(repaired / "summary.json"));
  for (const auto& g : summary.at("groups")) {
    const std::string name = controller_title(g.at("controller").get<std::string>());
    const auto rows = md_rows(md, {"S1b", name});
    const std::string completed = std::to_string(g.at("completed").get<long>()) + "/" +
                                  std::to_string(g.at("runs").get<long>()) + " = ";
    bool found = false;
    for (const auto& row : rows)
      if (row.size() > 3 && row[3].rfind(completed, 0) == 0) found = true;
    EXPECT_TRUE(found) << name << ": no row with the repaired completion " << completed;
  }
}

// The predictor's tables count the campaign's own runs: per controller, the predicted
// `diverges` that failed / completed, read here from runs.csv.
TEST_F(PaperFigures, ThePredictorTablesCountTheCampaignsRuns) {
  const std::string md = read_file(out_ / "paper.md");
  const auto at = md.find("\n**S1b, per_parameter** (runs failed / completed)\n");
  ASSERT_NE(at, std::string::npos);
  const std::string table = md.substr(at, md.find("\n\n**", at + 10) - at);
  const auto rows = md_rows(table, {"predicted `diverges`"});
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].size(), 4u);
  std::istringstream csv(read_file(out_ / "campaign" / "S1b" / "per_parameter" / "runs.csv"));
  std::string line;
  std::getline(csv, line);
  const auto header = remora::csv::split(line);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, std::array<long, 2>> counts;
  for (; std::getline(csv, line);) {
    const auto f = remora::csv::split(line);
    if (f.at(col("prediction")) != "diverges") continue;
    ++counts[f.at(col("controller"))][f.at(col("outcome")) == "completed" ? 1 : 0];
  }
  const char* controllers[] = {"asmc", "smc", "pd"};
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(rows[0][i + 1], std::to_string(counts[controllers[i]][0]) + " / " +
                                  std::to_string(counts[controllers[i]][1]))
        << controllers[i];
}

// The explanations of the paper's success: one row per explanation, whose completion over the
// draws is the count of its campaigns' runs.csv (read here), whose campaigns record the solver
// and the coupling they ran with, and whose one-sign seed runs are the files' own reading's.
TEST_F(PaperFigures, TheExplanationsTableCountsEachExplanationsOwnRuns) {
  const std::string md = read_file(out_ / "paper.md");
  ASSERT_NE(md.find("\n## The paper's success, explained\n"), std::string::npos);
  const auto unbold = [](std::string cell) {
    if (cell.size() > 4 && cell.rfind("**", 0) == 0) cell = cell.substr(2, cell.size() - 4);
    return cell;
  };
  ASSERT_EQ(md_rows(md, {"the paper"}).size(), 1u);
  for (const remora::Explanation& e : remora::kPaperExplanations) {
    const auto rows = md_rows(md, {e.name});
    ASSERT_EQ(rows.size(), 1u) << e.name;
    ASSERT_EQ(rows[0].size(), 10u) << e.name;
    long completed = 0, runs = 0;
    for (const char* scenario : {"S1b", "S2", "S3"}) {
      const fs::path dir = out_ / "campaign" / scenario / (std::string("explained_") + e.slug);
      const auto identity = nlohmann::json::parse(read_file(dir / "campaign.json"));
      EXPECT_EQ(identity.at("plant_integrator"), remora::to_string(e.integrator)) << dir;
      EXPECT_EQ(identity.at("current_coupling"), remora::to_string(e.coupling)) << dir;
      EXPECT_EQ(identity.at("mode"), remora::to_string(e.reading.mode)) << dir;
      std::istringstream csv(read_file(dir / "runs.csv"));
      std::string line;
      std::getline(csv, line);
      const auto header = remora::csv::split(line);
      const auto outcome = std::find(header.begin(), header.end(), "outcome") - header.begin();
      for (; std::getline(csv, line);) {
        ++runs;
        completed += remora::csv::split(line).at(static_cast<std::size_t>(outcome)) == "completed";
      }
    }
    EXPECT_EQ(runs, 3L * 3L * kDraws *
                        (e.reading.mode == remora::UncertaintyParams::Mode::uniform ? 2 : 1))
        << e.name;
    EXPECT_EQ(
        unbold(rows[0][2]).rfind(std::to_string(completed) + "/" + std::to_string(runs) + " = ", 0),
        0u)
        << e.name << ": " << rows[0][2];
  }
  // One-sign alone is the files' reading (uniform, s = +1): its seed runs are the files' runs.
  long files_completed = 0;
  for (const char* scenario : {"S1b", "S2", "S3"})
    for (const char* controller : {"asmc", "smc", "pd"})
      files_completed += nlohmann::json::parse(
                             read_file(out_ / (std::string(scenario) + "_" + controller + ".json")))
                             .at("completed")
                             .get<bool>();
  const auto one_sign = md_rows(md, {"one-sign reading"});
  ASSERT_EQ(one_sign.size(), 1u);
  EXPECT_EQ(unbold(one_sign[0][1]).rfind(std::to_string(files_completed) + "/9 = ", 0), 0u)
      << one_sign[0][1];
  EXPECT_NE(md.find("\nClosest to the paper: "), std::string::npos);
  // An explanation's campaign is the campaign of a scenario file that sets the same fields.
  ScratchDir scratch("figures-explained");
  std::string s1b = read_file(kScenarios / "S1b.yaml");
  const std::string current = "\n  enabled: true\n  mu_c: 1";
  ASSERT_NE(s1b.find(current), std::string::npos);
  s1b.replace(s1b.find(current), current.size(), "\n  coupling: damping_only" + current);
  remora::test::write_file(scratch.path() / "S1b.yaml", s1b);
  const fs::path dir = scratch.path() / "out";
  const auto r = run_command(
      std::string("'") + REMORA_EXE + "' campaign '" + (scratch.path() / "S1b.yaml").string() +
          "' --runs " + std::to_string(kDraws) + " --uncertainty per_parameter --quiet --out '" +
          dir.string() + "'",
      scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(dir / "runs.csv"),
            read_file(out_ / "campaign" / "S1b" / "explained_damping_only" / "runs.csv"));
}

// A bad --draws is refused before anything runs: exit 2, the flag and the value named, no
// output folder.
TEST(PaperDraws, BadValuesAreRefusedWithExitTwoAndNoOutput) {
  ScratchDir scratch("figures-bad-draws");
  for (const std::string bad : {"-1", "abc", "1.5", "4x", "", "100000001"}) {
    const fs::path out = scratch.path() / "out";
    const auto r = run_command(std::string("'") + REMORA_EXE + "' paper --quiet --draws '" + bad +
                                   "' --out '" + out.string() + "'",
                               scratch.path());
    EXPECT_EQ(r.status, 2) << "'" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--draws: must be an integer in [0, 100000000]"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("got '" + bad + "'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "'" << bad << "': nothing written";
  }
  for (const std::string bad : {"-1", "abc", "100000001"}) {
    const fs::path out = scratch.path() / "out";
    const auto r = run_command(std::string("'") + REMORA_EXE + "' paper --quiet --uniform-draws '" +
                                   bad + "' --out '" + out.string() + "'",
                               scratch.path());
    EXPECT_EQ(r.status, 2) << "'" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--uniform-draws: must be an integer in [0, 100000000]"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out)) << "'" << bad << "': nothing written";
  }
  for (const std::string bad : {"-1", "abc", "100000001"}) {
    const fs::path out = scratch.path() / "out";
    const auto r =
        run_command(std::string("'") + REMORA_EXE + "' paper --quiet --explanation-draws '" + bad +
                        "' --out '" + out.string() + "'",
                    scratch.path());
    EXPECT_EQ(r.status, 2) << "'" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--explanation-draws: must be an integer in [0, 100000000]"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out)) << "'" << bad << "': nothing written";
  }
}

// Every scenario file of --scenarios is read before the first run: with S3.yaml missing or bad,
// nothing runs and nothing is written, not even S1a's files.
TEST(PaperScenarios, AMissingOrBadFileIsRefusedBeforeTheFirstRun) {
  ScratchDir scratch("figures-paper-scenarios");
  const fs::path scenarios = scratch.path() / "scenarios";
  fs::create_directories(scenarios);
  for (const char* name : {"S1a.yaml", "S1b.yaml", "S2.yaml"})
    fs::copy_file(kScenarios / name, scenarios / name);
  const auto paper = [&](const fs::path& out) {
    return run_command(std::string("'") + REMORA_EXE + "' paper --quiet --no-figures --draws 0 " +
                           "--scenarios '" + scenarios.string() + "' --out '" + out.string() + "'",
                       scratch.path());
  };
  const auto missing = paper(scratch.path() / "out");
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_NE(missing.err.find((scenarios / "S3.yaml").string()), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "out")) << "nothing written";
  remora::test::write_file(scenarios / "S3.yaml", "name: S3\nduration: -1\n");
  const auto bad = paper(scratch.path() / "out2");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("S3.yaml:"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "out2")) << "nothing written";
}

TEST(PaperWithoutGnuplot, StillWritesTheDataAndSaysWhyFiguresAreMissing) {
  ScratchDir scratch("figures-no-gnuplot");
  const fs::path empty_bin = scratch.path() / "bin";  // PATH with no gnuplot in it
  fs::create_directories(empty_bin);
  const fs::path out = scratch.path() / "out";
  const auto r = run_command("env PATH='" + empty_bin.string() + "' '" + REMORA_EXE +
                                 "' paper --draws 0 --out '" + out.string() + "'",
                             scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("gnuplot not found on PATH: figures skipped; the CSV data is in"),
            std::string::npos)
      << r.err;
  for (const auto& s : kScenarioNames)
    for (const auto& c : kControllers) {
      EXPECT_TRUE(fs::exists(out / (s + "_" + c + ".csv"))) << s << c;
      EXPECT_TRUE(fs::exists(out / (s + "_" + c + ".json"))) << s << c;
    }
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string ext = entry.path().extension().string();
    EXPECT_TRUE(ext != ".png" && ext != ".svg") << entry.path();
  }
  const std::string html = read_file(out / "report.html");
  EXPECT_NE(html.find("gnuplot not found on PATH"), std::string::npos);
  EXPECT_NE(html.find("<th>CTC-PD</th>"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  // --draws 0: no campaign, neither in the report nor on disk.
  EXPECT_FALSE(fs::exists(out / "campaign"));
  EXPECT_EQ(read_file(out / "paper.md").find("## Campaign"), std::string::npos);
  EXPECT_NE(read_file(out / "paper.md").find("uniform, s = −1"), std::string::npos)
      << "the uniform reading at the files' seed is shown without a campaign too";
}

TEST(RunPlot, DrawsTheEightFiguresOfOneRun) {
  ScratchDir scratch("figures-run");
  if (remora::find_on_path("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  const auto r =
      run_command(std::string("'") + REMORA_EXE + "' run '" + (kScenarios / "S1a.yaml").string() +
                      "' --plot --out '" + scratch.path().string() + "'",
                  scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string f :
       {"velocity_linear", "velocity_angular", "thrusts_horizontal", "thrusts_vertical", "gains",
        "sigma", "trajectory_3d", "trajectory_xy"}) {
    EXPECT_TRUE(is_png(scratch.path() / ("S1a_asmc_" + f + ".png"))) << f;
    EXPECT_TRUE(is_svg(scratch.path() / ("S1a_asmc_" + f + ".svg"))) << f;
  }
}

// Progress: "\r[label] bar  42%" when enabled, nothing otherwise, and throttled.
TEST(Progress, DrawsLabelAndPercentOnlyWhenEnabled) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    remora::Progress p(f, true);
    for (int i = 0; i <= 10000; ++i) p.update("S3 asmc", i / 10000.0);
  }
  ASSERT_EQ(std::fseek(f, 0, SEEK_SET), 0);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  EXPECT_NE(text.find("\r[S3 asmc] "), std::string::npos) << text;
  EXPECT_NE(text.find("100%"), std::string::npos);
  EXPECT_LT(std::count(text.begin(), text.end(), '\r'), 120) << "throttled to percent steps";

  std::FILE* g = std::tmpfile();
  {
    remora::Progress quiet(g, false);
    quiet.update("S3 asmc", 0.5);
    EXPECT_FALSE(quiet.enabled());
  }
  EXPECT_EQ(std::ftell(g), 0L);
  std::fclose(g);
}

TEST(Progress, ShowsOnATerminalAndNotInAFileOrWithQuiet) {
  ScratchDir scratch("figures-progress");
  const std::string run = std::string("'") + REMORA_EXE + "' run '" +
                          (kScenarios / "S1a.yaml").string() + "' --out '" +
                          scratch.path().string() + "'";
  const auto in_file = run_command(run, scratch.path());
  ASSERT_EQ(in_file.status, 0) << in_file.err;
  EXPECT_EQ(in_file.err.find('\r'), std::string::npos) << "stderr is a file: no progress";
  if (remora::find_on_path("script").empty()) GTEST_SKIP() << "no `script` to make a terminal";
  // util-linux `script` runs the command on a pseudo-terminal and copies what it shows.
  const auto on_tty = run_command("script -qec \"" + run + "\" /dev/null", scratch.path());
  EXPECT_NE(on_tty.out.find("[S1a asmc]"), std::string::npos) << on_tty.out;
  const auto quiet = run_command("script -qec \"" + run + " --quiet\" /dev/null", scratch.path());
  EXPECT_EQ(quiet.out.find("[S1a asmc]"), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("completed"), std::string::npos) << quiet.out;
}

TEST(MarkdownToHtml, TablesHeadingsEscapedBarsAndRawHtml) {
  const std::string html = remora::markdown_to_html(
      "## Table <3>\n\n| a | b |\n|---|---|\n| 1 | max \\|σ_i\\| below μ |\n\n"
      "text `code` **bold** <script>x</script>\n");
  // md4c's layout: one element per line.
  const auto has = [&](const std::string& part) { return html.find(part) != std::string::npos; };
  EXPECT_TRUE(has("<h2>Table &lt;3&gt;</h2>")) << html;
  EXPECT_TRUE(has("<th>a</th>")) << html;
  EXPECT_TRUE(has("<th>b</th>")) << html;
  EXPECT_TRUE(has("<td>max |σ_i| below μ</td>")) << html;
  EXPECT_TRUE(
      has("<p>text <code>code</code> <strong>bold</strong> &lt;script&gt;x&lt;/script&gt;</p>"))
      << html;
  EXPECT_FALSE(has("<script>")) << "raw HTML stays text";
}

}  // namespace
