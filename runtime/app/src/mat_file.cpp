#include "remora/app/mat_file.h"

#include <filesystem>
#include <matio.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "remora/app/runner.h"
#include "remora/io/csv.h"

namespace remora {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// A MATLAB identifier: letters, digits and underscores, starting with a letter, at most 63.
std::string matlab_identifier(const std::string& name) {
  std::string id;
  for (char c : name) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) id = "run_" + id;
  return id.substr(0, 63);
}

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

Var char_var(const char* name, const std::string& text) {
  size_t dims[2] = {1, text.size()};
  // MAT_F_DONT_COPY_DATA is not used: matio copies the bytes, so `text` may go away.
  return Var(
      Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(text.data()), 0));
}

Var double_var(const char* name, const double* values, std::size_t rows, std::size_t cols) {
  size_t dims[2] = {rows, cols};
  return Var(
      Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(values), 0));
}

Var uint64_var(const char* name, const std::uint64_t* values, std::size_t rows, std::size_t cols) {
  size_t dims[2] = {rows, cols};
  return Var(Mat_VarCreate(name, MAT_C_UINT64, MAT_T_UINT64, 2, dims,
                           const_cast<std::uint64_t*>(values), 0));
}

Var struct_var(const char* name, const std::vector<std::string>& fields) {
  std::vector<const char*> names;
  names.reserve(fields.size());
  for (const std::string& f : fields) names.push_back(f.c_str());
  size_t dims[2] = {1, 1};
  return Var(Mat_VarCreateStruct(name, 2, dims, names.data(), static_cast<unsigned>(names.size())));
}

// Gives `field` to the struct (which then owns it).
void set_field(matvar_t* s, const std::string& field, Var value, const std::string& path) {
  if (!value) throw std::runtime_error("cannot create the field '" + field + "' of " + path);
  if (Mat_VarSetStructFieldByName(s, field.c_str(), 0, value.get()) != nullptr)
    throw std::runtime_error("cannot set the field '" + field + "' of " + path);
  static_cast<void>(value.release());  // the struct owns it now
}

}  // namespace

TimeSeriesTable read_time_series_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  TimeSeriesTable table;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": no header line");
  if (!line.empty()) table.columns = csv::split(line);
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = csv::split(line);
    if (cells.size() != table.columns.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " +
                               std::to_string(cells.size()) + " values for " +
                               std::to_string(table.columns.size()) + " columns");
    for (const std::string& cell : cells) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + cell +
                                 "' is not a number");
      table.values.push_back(v);
    }
  }
  return table;
}

std::string time_series_column_unit(const std::string& c) {
  static const char* const linear[] = {"x", "y", "z"};
  static const char* const angular[] = {"phi", "theta", "psi"};
  for (const char* n : linear) {
    if (c == n) return "m";
    if (c == std::string(n) + "_dot") return "m/s";
  }
  for (const char* n : angular) {
    if (c == n) return "rad";
    if (c == std::string(n) + "_dot") return "rad/s";
  }
  if (c == "t") return "s";
  if (c == "u" || c == "v" || c == "w" || c == "u_d" || c == "v_d" || c == "w_d") return "m/s";
  if (c == "p" || c == "q" || c == "r" || c == "p_d" || c == "q_d" || c == "r_d") return "rad/s";
  if (starts_with(c, "vc_")) return "m/s";
  if (starts_with(c, "tau_")) return "N";  // commanded and applied thrusts
  // sigma = edot + lambda e (eq. 41); K multiplies |sigma|^(1/2) into an acceleration (eq. 46).
  const bool first_three = c.size() > 2 && c.back() >= '1' && c.back() <= '3';
  if (starts_with(c, "sigma_")) return first_three ? "m/s" : "rad/s";
  if (starts_with(c, "K_")) return first_three ? "m^0.5/s^1.5" : "rad^0.5/s^1.5";
  if (c == "allocation_error") return "N, N m (generalized forces, mixed)";
  return "-";  // waypoint index, allocation rank
}

namespace {

// The .mat of write_mat_file, written to `file` (a temporary of a transaction); `mat_path` is
// the name in messages.
void write_mat_to(const std::string& file, const std::string& mat_path, const std::string& csv_path,
                  const std::string& json_path, const std::string& struct_name) {
  const TimeSeriesTable table = read_time_series_csv(csv_path);
  const std::string summary = json_path.empty() ? std::string("{}") : read_text_file(json_path);
  const nlohmann::json j = nlohmann::json::parse(summary, nullptr, false);

  std::vector<std::string> fields = table.columns;
  for (const char* f :
       {"units", "scenario", "controller", "vehicle", "seed", "completed", "summary_json"})
    fields.emplace_back(f);
  Var run = struct_var(matlab_identifier(struct_name).c_str(), fields);
  Var units = struct_var("units", table.columns);
  if (!run || !units) throw std::runtime_error("cannot create the structs of " + mat_path);

  const std::size_t rows = table.rows(), cols = table.columns.size();
  std::vector<double> column(rows);
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t r = 0; r < rows; ++r) column[r] = table.values[r * cols + c];
    set_field(run.get(), table.columns[c],
              double_var(table.columns[c].c_str(), column.data(), rows, 1), mat_path);
    set_field(units.get(), table.columns[c],
              char_var(table.columns[c].c_str(), time_series_column_unit(table.columns[c])),
              mat_path);
  }
  set_field(run.get(), "units", std::move(units), mat_path);
  auto text = [&](const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>()
                                                                  : std::string();
  };
  for (const char* key : {"scenario", "controller", "vehicle"})
    set_field(run.get(), key, char_var(key, text(key)), mat_path);
  // The seed as the 64-bit unsigned integer it is (a double holds only 53 bits); 0x0 if absent.
  const bool has_seed = j.is_object() && j.contains("seed") && j["seed"].is_number_unsigned();
  const std::uint64_t seed = has_seed ? j["seed"].get<std::uint64_t>() : 0;
  set_field(run.get(), "seed", uint64_var("seed", &seed, has_seed ? 1 : 0, has_seed ? 1 : 0),
            mat_path);
  const double completed = j.is_object() && j.contains("completed") &&
                                   j["completed"].is_boolean() && j["completed"].get<bool>()
                               ? 1.0
                               : 0.0;
  set_field(run.get(), "completed", double_var("completed", &completed, 1, 1), mat_path);
  set_field(run.get(), "summary_json", char_var("summary_json", summary), mat_path);

  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error("cannot write " + mat_path);
  const int written = Mat_VarWrite(mat, run.get(), MAT_COMPRESSION_ZLIB);
  Mat_Close(mat);
  if (written != 0) throw std::runtime_error("cannot write " + mat_path);
}

}  // namespace

void write_mat_file(const std::string& mat_path, const std::string& csv_path,
                    const std::string& json_path, const std::string& struct_name) {
  // A transaction of one file: a unique temporary, removed on failure, renamed when whole.
  const std::filesystem::path path(mat_path);
  OutputTransaction output(path.has_parent_path() ? path.parent_path().string() : ".");
  write_mat_to(output.add(path.filename().string()), mat_path, csv_path, json_path, struct_name);
  output.commit();
}

std::string stage_run_mat_file(OutputTransaction& output, const std::string& base) {
  const std::string mat_path = output.dir() + "/" + base + ".mat";
  const std::string csv = output.temporary(base + ".csv"), json = output.temporary(base + ".json");
  if (csv.empty() || json.empty())
    throw std::runtime_error(mat_path + ": the run staged no CSV and JSON to convert");
  write_mat_to(output.add(base + ".mat"), mat_path, csv, json, base);
  return mat_path;
}

std::string write_run_mat_file(const RunResult& result) {
  if (result.csv_path.empty())
    throw std::runtime_error("run " + result.scenario + " " + result.controller +
                             " wrote no CSV to convert to .mat");
  std::string stem = result.csv_path;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0)
    stem.resize(stem.size() - 4);
  std::string path = stem + ".mat";
  // The struct is named after the file (S3_asmc, S1b_asmc_per_parameter), so that loading several
  // runs' files side by side keeps them apart.
  write_mat_file(path, result.csv_path, result.json_path,
                 std::filesystem::path(stem).filename().string());
  return path;
}

}  // namespace remora
