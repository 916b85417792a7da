// The figures of a campaign folder (`remora campaign --plot`, `campaign-merge --plot`,
// `campaign-figures DIR`): every figure is a PNG and an SVG of plausible size; the data fed to
// gnuplot (the .dat files beside the figures) hold what an independent computation on runs.csv
// gives — completion counts, the Wilson interval, type-7 quartiles, each run's margin and
// outcome; redrawing from the folder gives the same data; bad input is refused naming the file
// and line, with exit status 2 and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_command.h"
#include "remora/app/campaign_figures.h"

namespace fs = std::filesystem;
using remora::test::read_file;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::write_file;

namespace {

const std::string kScenarios = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/";
const std::vector<std::string> kIndicators = {"int_sigma_norm_dt", "int_tau_norm_dt",
                                              "kurtosis_tau_norm_plain"};
constexpr std::uintmax_t kMinPngBytes = std::uintmax_t{5} * 1024;
constexpr std::uintmax_t kMinSvgBytes = std::uintmax_t{2} * 1024;

std::string remora_cmd(const std::string& args) {
  return std::string("'") + REMORA_EXE + "' " + args;
}

std::string campaign(const std::string& args, const fs::path& out) {
  return remora_cmd("campaign '" + kScenarios + "S1b.yaml' " + args + " --quiet --out '" +
                    out.string() + "'");
}

// A CSV line's fields, quotes respected (the cause column may hold commas).
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      f.emplace_back();
    else
      f.back() += c;
  }
  return f;
}

// A CSV file (comment lines skipped) as rows of named fields.
std::vector<std::map<std::string, std::string>> read_table(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = fields_of(line);
    if (header.empty()) {
      header = f;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < f.size() && i < header.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::string& s) { return s == "nan" ? NAN : std::stod(s); }

// Type 7 (R's default, NumPy's "linear"): h = (n - 1) p, between the order statistics around h.
double type7(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - std::floor(h)) * (v[hi] - v[lo]);
}

// Wilson score interval at 95 %, from its formula.
std::pair<double, double> wilson(double k, double n) {
  const double z = 1.959963984540054, p = k / n, z2n = z * z / n;
  const double centre = (p + z2n / 2.0) / (1.0 + z2n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / (1.0 + z2n);
  return {centre - half, centre + half};
}

std::vector<std::string> stems_of(const std::vector<std::string>& controllers) {
  std::vector<std::string> stems = {"campaign_completion"};
  for (const std::string& i : kIndicators) stems.push_back("campaign_box_" + i);
  for (const std::string& c : controllers) stems.push_back("campaign_margin_" + c);
  return stems;
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".remora-tmp", 0) == 0) return true;
  return false;
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// One small campaign (S1b, 6 runs, the three controllers, per_parameter: some diverge) drawn
// with --plot, for every test.
class CampaignFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir("campaign-figures");
    dir_ = scratch_->path() / "c";
    const auto r = run_command(
        campaign("--runs 6 --jobs 2 --plot --uncertainty per_parameter", dir_), scratch_->path());
    status_ = r.status;
    err_ = r.err;
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(status_, 0) << err_; }
  static ScratchDir* scratch_;
  static fs::path dir_;
  static int status_;
  static std::string err_;
};
ScratchDir* CampaignFigures::scratch_ = nullptr;
fs::path CampaignFigures::dir_;
int CampaignFigures::status_ = -1;
std::string CampaignFigures::err_;

TEST_F(CampaignFigures, EveryFigureIsAPngAndAnSvgOfPlausibleSize) {
  for (const std::string& stem : stems_of({"asmc", "smc", "pd"})) {
    const fs::path png = dir_ / (stem + ".png"), svg = dir_ / (stem + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_GT(fs::file_size(png), kMinPngBytes) << png;
    EXPECT_GT(fs::file_size(svg), kMinSvgBytes) << svg;
    const std::string bytes = read_file(png);
    ASSERT_GE(bytes.size(), 24u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    EXPECT_EQ(bytes.substr(12, 4), "IHDR") << png;
    const auto be32 = [&](std::size_t at) {
      std::uint32_t v = 0;
      for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
      return v;
    };
    EXPECT_EQ(be32(16), 1200u) << png;  // finish.gp's PNG size
    EXPECT_EQ(be32(20), 700u) << png;
    const std::string text = read_file(svg);
    EXPECT_NE(text.find("</svg>"), std::string::npos) << svg;
    EXPECT_NE(text.find("S1b"), std::string::npos) << svg << " names its scenario";
    EXPECT_TRUE(fs::exists(dir_ / (stem + ".dat"))) << stem;
  }
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(CampaignFigures, CompletionDataAreTheCountsOfRunsCsvWithTheWilsonInterval) {
  std::map<std::string, std::pair<int, int>> counts;  // controller: completed, runs
  for (const auto& row : read_table(dir_ / "runs.csv")) {
    auto& c = counts[row.at("controller")];
    c.first += row.at("outcome") == "completed";
    ++c.second;
  }
  ASSERT_EQ(counts.size(), 3u);
  const auto summary = nlohmann::json::parse(read_file(dir_ / "summary.json"));
  const auto data = read_table(dir_ / "campaign_completion.dat");
  ASSERT_EQ(data.size(), 3u);
  std::vector<std::string> order;
  for (const auto& row : data) {
    order.push_back(row.at("controller"));
    const auto [completed, runs] = counts.at(row.at("controller"));
    EXPECT_EQ(row.at("mode"), "per_parameter");
    EXPECT_EQ(std::stoi(row.at("runs")), 6);
    EXPECT_EQ(std::stoi(row.at("runs")), runs);
    EXPECT_EQ(std::stoi(row.at("completed")), completed);
    EXPECT_DOUBLE_EQ(num(row.at("rate")), static_cast<double>(completed) / runs);
    const auto [low, high] = wilson(completed, runs);
    EXPECT_NEAR(num(row.at("wilson_low")), low, 1e-12) << row.at("controller");
    EXPECT_NEAR(num(row.at("wilson_high")), high, 1e-12) << row.at("controller");
    for (const auto& g : summary.at("groups"))
      if (g.at("controller") == row.at("controller")) {
        EXPECT_EQ(num(row.at("wilson_low")), g.at("completion_rate_wilson95")[0].get<double>());
        EXPECT_EQ(num(row.at("wilson_high")), g.at("completion_rate_wilson95")[1].get<double>());
      }
  }
  EXPECT_EQ(order, (std::vector<std::string>{"asmc", "smc", "pd"}));
}

TEST_F(CampaignFigures, BoxDataAreTheType7QuantilesOfTheCompletedRuns) {
  const auto rows = read_table(dir_ / "runs.csv");
  const auto summary = nlohmann::json::parse(read_file(dir_ / "summary.json"));
  int boxes = 0;
  for (const std::string& indicator : kIndicators) {
    const auto data = read_table(dir_ / ("campaign_box_" + indicator + ".dat"));
    ASSERT_EQ(data.size(), 3u) << indicator;
    for (const auto& box : data) {
      std::vector<double> v;
      for (const auto& row : rows)
        if (row.at("controller") == box.at("controller") && row.at("outcome") == "completed")
          v.push_back(num(row.at(indicator)));
      ASSERT_EQ(std::stoul(box.at("n")), v.size()) << indicator << " " << box.at("controller");
      if (v.empty()) {
        EXPECT_EQ(box.at("median"), "nan");
        continue;
      }
      ++boxes;
      const std::vector<std::pair<std::string, double>> expected = {
          {"min", *std::min_element(v.begin(), v.end())},
          {"p5", type7(v, 0.05)},
          {"q1", type7(v, 0.25)},
          {"median", type7(v, 0.5)},
          {"q3", type7(v, 0.75)},
          {"p95", type7(v, 0.95)},
          {"max", *std::max_element(v.begin(), v.end())}};
      for (const auto& [column, value] : expected)
        EXPECT_NEAR(num(box.at(column)), value, 1e-12 * std::max(1.0, std::abs(value)))
            << indicator << " " << box.at("controller") << " " << column;
      EXPECT_LE(num(box.at("p5")), num(box.at("q1")));
      EXPECT_LE(num(box.at("q1")), num(box.at("median")));
      EXPECT_LE(num(box.at("median")), num(box.at("q3")));
      EXPECT_LE(num(box.at("q3")), num(box.at("p95")));
      // summary.json's median and p5 / p95 are the same statistics of the same runs.
      for (const auto& g : summary.at("groups"))
        if (g.at("controller") == box.at("controller")) {
          const auto& d = g.at("indicators").at(indicator);
          EXPECT_EQ(num(box.at("median")), d.at("median").get<double>());
          EXPECT_EQ(num(box.at("p5")), d.at("p5").get<double>());
          EXPECT_EQ(num(box.at("p95")), d.at("p95").get<double>());
        }
    }
  }
  EXPECT_GT(boxes, 0) << "no controller completed a run: nothing was compared";
  // The y axis holds every box and whisker (only a min or max far out is written at the edge).
  for (const auto& f : remora::plan_campaign_figures(dir_.string()).figures) {
    if (f.script != "campaign_box.gp") continue;
    std::map<std::string, double> n(f.numbers.begin(), f.numbers.end());
    for (const auto& box : read_table(dir_ / (f.figure.stem + ".dat"))) {
      if (box.at("n") == "0") continue;
      EXPECT_LT(n.at("ylo"), num(box.at("p5"))) << f.figure.stem;
      EXPECT_GT(n.at("yhi"), num(box.at("p95"))) << f.figure.stem;
    }
  }
}

TEST_F(CampaignFigures, MarginDataAreEachRunsMarginAndOutcome) {
  const auto rows = read_table(dir_ / "runs.csv");
  for (const std::string c : {"asmc", "smc", "pd"}) {
    const auto data = read_table(dir_ / ("campaign_margin_" + c + ".dat"));
    std::vector<std::map<std::string, std::string>> expected;
    for (const auto& row : rows)
      if (row.at("controller") == c) expected.push_back(row);
    ASSERT_EQ(data.size(), expected.size()) << c;
    const std::vector<std::string> outcomes = {"completed", "diverged", "singular", "too_stiff"};
    for (std::size_t i = 0; i < data.size(); ++i) {
      for (const char* column : {"run", "sign", "outcome", "margin_min", "margin_yaw",
                                 "predicted_divergence", "end_time"})
        EXPECT_EQ(data[i].at(column), expected[i].at(column)) << c << " row " << i << " " << column;
      EXPECT_EQ(outcomes.at(std::stoul(data[i].at("outcome_code"))), data[i].at("outcome"));
    }
  }
}

TEST_F(CampaignFigures, RedrawingFromTheFolderGivesTheSameData) {
  const fs::path copy = scratch_->path() / "copy";
  fs::create_directories(copy);
  for (const char* f : {"runs.csv", "summary.json", "campaign.json"})
    fs::copy_file(dir_ / f, copy / f);
  const auto r =
      run_command(remora_cmd("campaign-figures --quiet '" + copy.string() + "'"), scratch_->path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("drew 7 figures"), std::string::npos) << r.out;
  for (const std::string& stem : stems_of({"asmc", "smc", "pd"})) {
    EXPECT_EQ(read_file(copy / (stem + ".dat")), read_file(dir_ / (stem + ".dat"))) << stem;
    EXPECT_TRUE(fs::exists(copy / (stem + ".png"))) << stem;
  }
}

TEST_F(CampaignFigures, WithoutGnuplotTheDataStayAndTheCommandSaysWhy) {
  const fs::path copy = scratch_->path() / "nognuplot";
  fs::create_directories(copy);
  for (const char* f : {"runs.csv", "summary.json", "campaign.json"})
    fs::copy_file(dir_ / f, copy / f);
  const auto r = run_command(
      "PATH=/nonexistent " + remora_cmd("campaign-figures --quiet '" + copy.string() + "'"),
      scratch_->path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("gnuplot not found on PATH"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(copy / "campaign_completion.dat"));
  EXPECT_FALSE(fs::exists(copy / "campaign_completion.png"));
  EXPECT_FALSE(has_temporaries(copy));
}

TEST_F(CampaignFigures, BadInputIsRefusedWithTheFileAndLineAndNothingWritten) {
  const std::string csv = read_file(dir_ / "runs.csv");
  std::vector<std::string> lines;
  {
    std::istringstream in(csv);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_GE(lines.size(), 4u);
  const auto header = fields_of(lines[0]);
  const auto column = static_cast<std::size_t>(
      std::find(header.begin(), header.end(), "margin_min") - header.begin());
  ASSERT_LT(column, header.size());
  auto join = [](const std::vector<std::string>& f) {
    std::string s;
    for (std::size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
    return s;
  };
  auto with_line = [&](std::size_t index, const std::string& replacement) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i)
      text += (i == index ? replacement : lines[i]) + "\n";
    return text;
  };
  auto garbled = fields_of(lines[2]);
  garbled[column] = "abc";
  auto no_margin = header;
  no_margin[column] = "margin_smallest";
  std::string dropped;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (i != 3) dropped += lines[i] + "\n";

  struct Case {
    std::string name, runs_csv;  // runs_csv "-": none
    bool summary;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"missing", "-", true, "/runs.csv: no such file"},
      {"empty", "", true, "/runs.csv:1: empty"},
      {"garbled", with_line(2, join(garbled)), true,
       "/runs.csv:3: field 'margin_min' is 'abc', expected a number"},
      {"cut", with_line(3, lines[3].substr(0, lines[3].size() / 2)), true, "/runs.csv:4: "},
      {"header", with_line(0, join(no_margin)), true,
       "/runs.csv:1: the header has no column 'margin_min'"},
      {"header_only", lines[0] + "\n", true, "/runs.csv: no rows"},
      {"no_summary", csv, false, "/summary.json: no such file"},
      {"other_summary", dropped, true, "/summary.json: field 'groups[controller="},
  };
  for (const Case& c : cases) {
    const fs::path dir = scratch_->path() / ("bad_" + c.name);
    fs::create_directories(dir);
    if (c.runs_csv != "-") write_file(dir / "runs.csv", c.runs_csv);
    if (c.summary) fs::copy_file(dir_ / "summary.json", dir / "summary.json");
    const auto before = files_in(dir);
    const auto r = run_command(remora_cmd("campaign-figures --quiet '" + dir.string() + "'"),
                               scratch_->path());
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(dir.string() + c.expected), std::string::npos) << c.name << ": " << r.err;
    if (c.name == "other_summary") {
      EXPECT_NE(r.err.find("summary.json is not runs.csv's"), std::string::npos) << r.err;
    }
    EXPECT_EQ(files_in(dir), before) << c.name << ": nothing written";
  }
  // The library refuses the same way, before anything is drawn.
  const fs::path dir = scratch_->path() / "bad_garbled";
  try {
    remora::plan_campaign_figures(dir.string());
    ADD_FAILURE() << "a garbled runs.csv was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv:3:"), std::string::npos) << e.what();
  }
}

// Reading "several modes": a uniform campaign has a box per controller and sign.
TEST(CampaignFiguresModes, AUniformCampaignHasAGroupPerControllerAndSign) {
  ScratchDir scratch("campaign-figures-uniform");
  const fs::path dir = scratch.path() / "u";
  const auto r =
      run_command(campaign("--runs 2 --jobs 2 --uncertainty uniform --controllers asmc,pd", dir),
                  scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const remora::CampaignFigurePlan plan = remora::plan_campaign_figures(dir.string());
  std::vector<std::string> stems;
  stems.reserve(plan.figures.size());
  for (const auto& f : plan.figures) stems.push_back(f.figure.stem);
  EXPECT_EQ(stems, stems_of({"asmc", "pd"}));
  std::map<std::string, std::string> data(plan.data.begin(), plan.data.end());
  const fs::path written = scratch.path() / "completion.dat";
  write_file(written, data.at("campaign_completion.dat"));
  std::vector<std::pair<std::string, std::string>> groups;
  for (const auto& row : read_table(written)) {
    groups.emplace_back(row.at("mode"), row.at("controller"));
    EXPECT_EQ(row.at("runs"), "2");
  }
  EXPECT_EQ(
      groups,
      (std::vector<std::pair<std::string, std::string>>{
          {"uniform+", "asmc"}, {"uniform+", "pd"}, {"uniform-", "asmc"}, {"uniform-", "pd"}}));
}

// campaign-merge --plot draws the merged campaign's figures.
TEST(CampaignFiguresMerge, MergePlotDrawsTheMergedCampaign) {
  ScratchDir scratch("campaign-figures-merge");
  for (const char* shard : {"1", "2"}) {
    const auto r = run_command(campaign(std::string("--runs 4 --jobs 2 --controllers asmc "
                                                    "--shard ") +
                                            shard + "/2",
                                        scratch.path() / shard),
                               scratch.path());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const fs::path merged = scratch.path() / "merged";
  const auto r = run_command(
      remora_cmd("campaign-merge --plot --quiet '" + (scratch.path() / "1").string() + "' '" +
                 (scratch.path() / "2").string() + "' --out '" + merged.string() + "'"),
      scratch.path());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string& stem : stems_of({"asmc"})) {
    EXPECT_GT(fs::file_size(merged / (stem + ".png")), kMinPngBytes) << stem;
  }
  const auto data = read_table(merged / "campaign_completion.dat");
  ASSERT_EQ(data.size(), 1u);
  EXPECT_EQ(data[0].at("runs"), "4");
  EXPECT_FALSE(fs::exists(merged / "campaign_margin_smc.png"));
}

}  // namespace
