// The CSV codec (remora/io/csv.h): fields and numbers read back as written.
#include "remora/io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace {

using remora::csv::field;
using remora::csv::line;
using remora::csv::number;
using remora::csv::parse_number;
using remora::csv::split;

TEST(Csv, PlainFieldsAreWrittenAsTheyAre) {
  EXPECT_EQ(field("asmc"), "asmc");
  EXPECT_EQ(field(""), "");
  EXPECT_EQ(line({"run", "controller", ""}), "run,controller,\n");
}

TEST(Csv, FieldsWithCommasQuotesOrLineBreaksAreQuoted) {
  EXPECT_EQ(field("a,b"), "\"a,b\"");
  EXPECT_EQ(field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(field("two\nlines\r"), "\"two lines \"");
}

TEST(Csv, FieldsRoundTripThroughALine) {
  const std::vector<std::string> texts = {"run", "", "a,b", "\"quoted\"", ",", "\"\"", "x\"y,z"};
  std::vector<std::string> fields;
  fields.reserve(texts.size());
  for (const std::string& t : texts) fields.push_back(field(t));
  std::string text = line(fields);
  ASSERT_EQ(text.back(), '\n');
  text.pop_back();
  EXPECT_EQ(split(text), texts);
}

TEST(Csv, SplitReadsEmptyFieldsAndAnEmptyLine) {
  EXPECT_EQ(split(""), std::vector<std::string>{""});
  EXPECT_EQ(split("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
}

TEST(Csv, NumbersRoundTripExactly) {
  const double values[] = {
      0.0, -0.0, 1.0, 0.1, -2.5e-7, 1e300, 4.9e-324, 5.67e8, std::numeric_limits<double>::max()};
  for (double v : values) {
    const std::optional<double> back = parse_number(number(v));
    ASSERT_EQ(back, std::optional<double>(v)) << number(v);
    EXPECT_EQ(std::signbit(back.value_or(1.0)), std::signbit(v));
  }
  EXPECT_EQ(number(0.1), "0.1");
  EXPECT_EQ(number(5.67e8), "567000000");
}

TEST(Csv, NonFiniteNumbersAreWords) {
  EXPECT_EQ(number(std::nan("")), "nan");
  EXPECT_EQ(number(HUGE_VAL), "inf");
  EXPECT_EQ(number(-HUGE_VAL), "-inf");
  EXPECT_TRUE(std::isnan(parse_number("nan").value_or(0.0)));
  EXPECT_EQ(parse_number("inf"), std::optional<double>(HUGE_VAL));
  EXPECT_EQ(parse_number("-inf"), std::optional<double>(-HUGE_VAL));
}

TEST(Csv, TextThatIsNotExactlyANumberIsRefused) {
  for (const char* text : {"", "x", "1.0x", "1,0", "nan ", "--1", "1e99999"})
    EXPECT_FALSE(parse_number(text).has_value()) << text;
}

}  // namespace
