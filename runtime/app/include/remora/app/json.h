// Eigen values as JSON (nlohmann::json): the one place the application's JSON outputs (run
// summaries, `remora dynamics` lines) turn vectors and matrices into arrays.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>

namespace remora {

/// A vector as a JSON array of numbers.
template <class Derived>
nlohmann::json json_list(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

/// A matrix as a JSON array of rows.
template <class Derived>
nlohmann::json json_rows(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(json_list(m.row(i)));
  return out;
}

/// A number, or null when it is not finite (NaN and infinity are not JSON).
inline nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace remora
