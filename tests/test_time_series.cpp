// The CSV time series (docs/performance.md, "Output off the hot path"): every finite double
// written by TimeSeriesWriter reads back through strtod as the same double, bit for bit, in the
// order given, across the blocks its formatting thread takes; that thread's write errors reach
// the caller; a writer dropped unfinished leaves nothing. The writer's number text
// (write_shortest_decimal) is fmt's "{}" text, byte for byte.
#include "remora/app/time_series.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/app/shortest_decimal.h"

namespace {

std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(TimeSeriesWriter, EveryFiniteValueReadsBackBitForBit) {
  constexpr std::size_t kColumns = 7;
  const std::vector<std::string> columns = {"a", "b", "c", "d", "e", "f", "g"};
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                1.0 / 3.0,
                                0.001,
                                6.0,
                                1e-5,
                                123456789.0,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::epsilon(),
                                2.2176868690778795,
                                2.217686869077879};
  std::mt19937_64 random(20191015);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  while (values.size() < 70000) {
    double x;  // random bit patterns: every exponent
    const std::uint64_t b = random();
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
    values.push_back(unit(random));               // values of the kind a run writes
    values.push_back(values[values.size() / 2]);  // repeated values (the writer caches texts)
  }
  while (values.size() % kColumns) values.push_back(0.5);

  const auto dir = std::filesystem::temp_directory_path() /
                   ("remora_test_time_series_" + std::to_string(random()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "values.csv").string();
  {
    remora::TimeSeriesWriter writer(path, columns);
    for (std::size_t r = 0; r < values.size(); r += kColumns) writer.row(&values[r], kColumns);
    writer.finish();
  }
  std::istringstream text(remora::read_text_file(path));
  std::string line;
  ASSERT_TRUE(std::getline(text, line));
  EXPECT_EQ(line, "a,b,c,d,e,f,g");
  std::size_t i = 0, mismatches = 0;
  while (std::getline(text, line)) {
    const char* p = line.c_str();
    for (std::size_t c = 0; c < kColumns; ++c) {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      ASSERT_NE(end, p) << "row " << i / kColumns << ": " << line;
      ASSERT_EQ(*end, c + 1 < kColumns ? ',' : '\0') << line;
      ASSERT_LT(i, values.size());
      if (bits_of(x) != bits_of(values[i])) ++mismatches;
      EXPECT_EQ(bits_of(x), bits_of(values[i]))
          << "value " << i << " read back from '"
          << std::string(p, static_cast<std::size_t>(end - p)) << "'";
      if (mismatches > 10) FAIL() << "more mismatches";
      ++i;
      p = end + 1;
    }
  }
  EXPECT_EQ(i, values.size());
  std::filesystem::remove_all(dir);
}

// write_shortest_decimal against fmt::format("{}"), the layout the CSV had before it and the
// text users know: random bit patterns (every exponent, infinities, NaNs), values of the kind a
// run writes, powers of ten with their neighbours, and the switch between fixed and exponent
// notation (first digit at 10^-5 / 10^-4 and 10^15 / 10^16). It writes nothing past its room.
TEST(ShortestDecimal, IsFmtsTextByteForByte) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1e-5,
                                1e-4,
                                9.9999999999999991e-5,
                                1e15,
                                1e16,
                                9999999999999998.0,
                                1.5e16,
                                123456789012345680.0,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  for (int p = -324; p <= 308; ++p) {
    const double x = std::pow(10.0, p);
    for (const double y :
         {x, std::nextafter(x, 0.0), std::nextafter(x, HUGE_VAL), 3 * x, 0.5 * x, -7.25 * x})
      values.push_back(y);
  }
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> run_like(-1000.0, 1000.0);
  for (int k = 0; k < 200000; ++k) {
    double x;
    const std::uint64_t b = random();
    std::memcpy(&x, &b, sizeof x);
    values.push_back(x);
    const double y = run_like(random);
    values.push_back(y);
    values.push_back(std::round(y * 100) / 100);  // sample times, rounded values
    values.push_back(std::round(y));
    values.push_back(y * 1e-7);
  }
  int differences = 0;
  for (const double x : values) {
    std::array<char, remora::kShortestDecimalRoom + 16> text;
    text.fill('#');
    const char* end = remora::write_shortest_decimal(x, text.data());
    const auto size = static_cast<std::size_t>(end - text.data());
    ASSERT_LE(size, static_cast<std::size_t>(remora::kShortestDecimalWidest))
        << fmt::format("{}", x);
    for (std::size_t i = remora::kShortestDecimalRoom; i < text.size(); ++i)
      ASSERT_EQ(text[i], '#') << "wrote past its room for " << fmt::format("{}", x);
    const std::string expected = fmt::format("{}", x);
    if (std::string(text.data(), size) != expected && ++differences <= 10)
      ADD_FAILURE() << "bits " << std::hex << bits_of(x) << ": '" << std::string(text.data(), size)
                    << "', fmt '" << expected << "'";
  }
  EXPECT_EQ(differences, 0) << "of " << values.size();
}

// A write error on the formatting thread (a full disk: /dev/full) is thrown to the caller by a
// later row(), not only at finish(), so a run stops instead of simulating on into the void.
TEST(TimeSeriesWriter, AWriteErrorOfItsThreadReachesTheCaller) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::vector<std::string> columns(8, "x");
  const std::vector<double> row(8, 1.0 / 3.0);  // 18 characters each: about 150 bytes a row
  bool thrown_by_row = false;
  std::string message;
  try {
    remora::TimeSeriesWriter writer("/dev/full-final-name-unused", columns, "/dev/full");
    for (int r = 0; r < 200000 && !thrown_by_row; ++r) {  // up to 30 MB
      try {
        writer.row(row.data(), row.size());
      } catch (const std::runtime_error& e) {
        thrown_by_row = true;
        message = e.what();
      }
    }
    if (!thrown_by_row) writer.finish();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_TRUE(thrown_by_row) << "the error came only at finish(), or never: " << message;
  EXPECT_NE(message.find("cannot write /dev/full"), std::string::npos) << message;
}

// A writer destroyed without finish() (a run that threw) stops its thread and removes its
// temporary: the folder is left as it was.
TEST(TimeSeriesWriter, AnUnfinishedWriterLeavesNothing) {
  std::mt19937_64 random(7);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("remora_test_time_series_" + std::to_string(random()));
  std::filesystem::create_directories(dir);
  {
    remora::TimeSeriesWriter writer((dir / "values.csv").string(), {"a", "b"});
    const double row[2] = {0.25, -1.5};
    for (int r = 0; r < 50000; ++r) writer.row(row, 2);  // several blocks handed over
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
