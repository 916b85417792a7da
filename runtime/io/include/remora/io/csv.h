// The CSV that Remora writes and reads (runs.csv, the figures' data files, the time series):
// fields separated by commas, one row a line, a field quoted as RFC 4180 does when it holds a
// comma, a quote or a line break; numbers in the shortest form that reads back exactly, or nan,
// inf, -inf.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace remora::csv {

/// `text` as one field: unchanged, or quoted ("" for a quote) when it holds a comma, a quote or a
/// line break; a line break becomes a space, so that a row stays one line.
std::string field(const std::string& text);

/// The fields of one line (without its line break): quotes removed, "" inside quotes read as ".
/// An empty line is one empty field.
std::vector<std::string> split(const std::string& line);

/// The fields (each already a field) joined by commas, with the line break.
std::string line(const std::vector<std::string>& fields);

/// The shortest decimal that reads back as the same double, or nan, inf, -inf.
std::string number(double value);

/// The double `text` holds, as number() writes it (any decimal form from_chars reads), or
/// nullopt when `text` is not exactly a number.
std::optional<double> parse_number(const std::string& text);

}  // namespace remora::csv
