// docs/bad-input.md, the classes of hostile but fair input and the tests that probe each: every
// class has a row, and every test a row names exists. The probes themselves are in the tests
// of the component whose input they are (test_scenario_file, test_dynamics_cli,
// test_generator_cli, test_output_folder, test_run_plot, ...).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "cli/run_command.h"

namespace fs = std::filesystem;
using remora::test::read_file;

namespace {

const fs::path kSource = REMORA_SOURCE_DIR;

TEST(BadInputTable, HasEveryClassAndEveryTestItNamesExists) {
  const std::string doc = read_file(kSource / "docs/bad-input.md");
  for (const char* cls :
       {"missing", "unreadable", "not YAML", "wrong type", "out of range", "unknown key",
        "non-finite", "overflow", "singular layout", "degenerate route", "singular state",
        "divergence", "full disk", "unwritable or shared output folder", "killed process"})
    EXPECT_NE(doc.find(std::string("\n| ") + cls + " |"), std::string::npos) << cls;
  std::string sources;
  for (const auto& e : fs::directory_iterator(kSource / "tests"))
    if (e.path().extension() == ".cpp") sources += read_file(e.path());
  const std::regex name("`([A-Z][A-Za-z0-9]*)[./]([A-Za-z0-9_]+)(/([A-Za-z0-9_*]+))?`");
  int named = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), name); it != std::sregex_iterator();
       ++it, ++named) {
    const std::string suite = (*it)[1], test = (*it)[2], instance = (*it)[4];
    const bool defined = sources.find("(" + suite + ", " + test + ")") != std::string::npos;
    EXPECT_TRUE(defined) << suite << "." << test << " is not a test";
    if (!instance.empty() && instance != "*") {
      EXPECT_NE(sources.find('"' + instance + '"'), std::string::npos) << instance;
    }
  }
  EXPECT_GT(named, 40);
}

}  // namespace
