// MATLAB-readable results: a run's CSV time series (and its JSON summary) as a MATLAB 5 .mat
// file with one struct per run, written with libmatio beside the CSV. Also the CSV reader that
// the Python module uses, so that both read the same numbers the CLI wrote.
#pragma once

#include <string>
#include <vector>

namespace remora {

struct RunResult;

/// A time-series CSV as read back: column names and the values, row-major.
struct TimeSeriesTable {
  std::vector<std::string> columns;
  std::vector<double> values;  // rows() x columns.size()
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

/// Reads a CSV written by TimeSeriesWriter. Throws std::runtime_error naming the file and the
/// line when it is unreadable or a row has the wrong number of values.
TimeSeriesTable read_time_series_csv(const std::string& path);

/// The unit of a time-series column (runner.h visit_time_series_columns), "-" for an index or a
/// count: e.g. "s" for t, "m" for x, "rad/s" for r, "N" for tau_s1.
std::string time_series_column_unit(const std::string& column);

/// Writes `mat_path` (MATLAB 5 format, compressed): one struct named after the run
/// (`<scenario>_<controller>`, made a MATLAB identifier) with a field per CSV column (column
/// vectors), `units` (a struct of strings, one per column), and `scenario`, `controller`,
/// `vehicle`, `seed`, `completed`, `summary_json` (the run's JSON summary text). Throws
/// std::runtime_error naming the path on failure.
void write_mat_file(const std::string& mat_path, const std::string& csv_path,
                    const std::string& json_path, const std::string& struct_name);

/// write_mat_file beside the run's CSV (same stem, `.mat`, the struct named after the stem);
/// returns its path. The run must have
/// written its CSV (RunOptions::out_dir not empty).
std::string write_run_mat_file(const RunResult& result);

}  // namespace remora
