// Every seed of the fuzz corpora (tests/fuzz/corpus/<target>/) and every input a fuzzer found
// (tests/fuzz/regressions/<target>/, one file per finding, named after it), fed to the same
// functions as the libFuzzer targets: a documented rejection passes, anything else escaping
// fails. This runs in the normal suite (any compiler); under .ci/sanitize it also checks them
// with AddressSanitizer and UndefinedBehaviorSanitizer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_inputs.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(REMORA_SOURCE_DIR) / "tests/fuzz" / kind / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != ".gitkeep")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Each input through `run`: no exception other than the documented rejections may escape.
void replay(const std::string& target, const std::function<void(const std::string&)>& run) {
  const auto seeds = inputs("corpus", target);
  EXPECT_FALSE(seeds.empty()) << "no seed in tests/fuzz/corpus/" << target;
  std::vector<fs::path> all = seeds;
  const auto found = inputs("regressions", target);
  all.insert(all.end(), found.begin(), found.end());
  for (const fs::path& file : all) {
    SCOPED_TRACE(file.string());
    const std::string text = contents(file);
    try {
      run(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what();
    }
  }
}

TEST(FuzzInputs, VehicleFile) { replay("vehicle_file", remora::fuzz::vehicle_file); }
TEST(FuzzInputs, ScenarioFile) { replay("scenario_file", remora::fuzz::scenario_file); }
TEST(FuzzInputs, DynamicsLines) { replay("dynamics_lines", remora::fuzz::dynamics_lines); }
TEST(FuzzInputs, CampaignJson) {
  replay("campaign_json", [](const std::string& t) { (void)remora::fuzz::campaign_json(t); });
}
TEST(FuzzInputs, RunsCsv) {
  replay("runs_csv", [](const std::string& t) { (void)remora::fuzz::runs_csv(t); });
}

// The seeds are accepted where they should be: the real vehicle files and scenario files parse.
TEST(FuzzInputs, RealFilesAreAccepted) {
  for (const fs::path& file : inputs("corpus", "vehicle_file")) {
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(remora::parse_vehicle(contents(file), file.string()));
  }
  for (const fs::path& file : inputs("corpus", "scenario_file")) {
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(remora::parse_scenario(contents(file), file.string()));
  }
  for (const fs::path& file : inputs("corpus", "campaign_json")) {
    SCOPED_TRACE(file.string());
    EXPECT_TRUE(remora::fuzz::campaign_json(contents(file)));
  }
  for (const fs::path& file : inputs("corpus", "runs_csv")) {
    SCOPED_TRACE(file.string());
    EXPECT_TRUE(remora::fuzz::runs_csv(contents(file)));
  }
}

}  // namespace
