// `remora run --plot` when gnuplot hangs: killed after its timeout, the run's data kept, the
// missing figures named.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "cli/run_command.h"
#include "cli/temporaries.h"

namespace fs = std::filesystem;
using remora::test::line_at;
using remora::test::quoted;
using remora::test::read_file;
using remora::test::remora_cmd;
using remora::test::replace_first;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::temporaries_in;
using remora::test::write_file;

namespace {

const fs::path kScenarios = fs::path(REMORA_SOURCE_DIR) / "runtime/app/scenarios";

TEST(RunPlot, HungGnuplotIsKilledAfterTheTimeoutAndItsFiguresReportedMissing) {
  ScratchDir dir("gnuplot-hung");
  fs::create_directories(dir.path() / "bin");
  write_file(dir.path() / "bin/gnuplot", "#!/bin/sh\nsleep 600\n");
  fs::permissions(dir.path() / "bin/gnuplot", fs::perms::owner_all);
  const fs::path out = dir.path() / "out";
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command("env REMORA_GNUPLOT_TIMEOUT=1 PATH=" + quoted(dir.path() / "bin") +
                                 ":/usr/bin:/bin " +
                                 remora_cmd("run " + quoted(kScenarios / "S1a.yaml") +
                                            " --plot --quiet --out " + quoted(out)),
                             dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 60) << "bounded by the timeout";
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("did not finish within 1 s and was killed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "S1a_asmc.csv"));
  EXPECT_TRUE(fs::exists(out / "S1a_asmc.json"));
  EXPECT_FALSE(fs::exists(out / "S1a_asmc_gains.svg"));
  EXPECT_TRUE(temporaries_in(out).empty());
}

}  // namespace
