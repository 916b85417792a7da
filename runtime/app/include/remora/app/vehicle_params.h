// Filling a generated model's Params from a vehicle file at run time (no regeneration): the file
// must have the model's structure — the same thrusters, by name and order — and its values
// replace the defaults. Structure is fixed at generation; values are not.
#pragma once

#include <Eigen/Core>

#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vector>

#include "remora/control/allocation.h"
#include "remora/control/kinematics.h"
#include "remora/control/thrusters.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora {

/// The line of the vehicle file where a parameter comes from: its thruster's `name:` for a
/// thruster parameter ("<thruster>_b_x", ...), else the `thrusters:` list (the model's
/// structure is the thrusters').
inline int line_of_parameter(const VehicleDescription& vehicle, const std::string& parameter) {
  for (const Thruster& t : vehicle.thrusters)
    if (parameter.rfind(t.name + "_", 0) == 0 && t.line > 0) return t.line;
  return vehicle.thrusters_line > 0 ? vehicle.thrusters_line : 1;
}

/// Params of Model with the values of `vehicle`. Throws VehicleFileError naming the file and the
/// field when the structure differs from the generated model's.
template <class Model>
typename Model::Params params_from_vehicle(const VehicleDescription& vehicle) {
  if (static_cast<int>(vehicle.thrusters.size()) != Model::num_thrusters)
    throw VehicleFileError(vehicle.file, vehicle.thrusters_line, "thrusters",
                           "has " + std::to_string(vehicle.thrusters.size()) +
                               " thrusters but the generated model '" + std::string(Model::name) +
                               "' has " + std::to_string(Model::num_thrusters) +
                               "; regenerate the model to change its structure");
  const auto table = parameter_table(vehicle);
  typename Model::Params params;
  std::set<std::string> assigned;
  for (const Parameter& entry : table) {
    bool found = false;
    params.for_each([&](std::string_view name, double& value) {
      if (name == entry.name) {
        value = entry.value;
        found = true;
      }
    });
    if (!found)
      throw VehicleFileError(vehicle.file, line_of_parameter(vehicle, entry.name), entry.name,
                             "is not a parameter of the generated model '" +
                                 std::string(Model::name) +
                                 "' (thruster names must match the generated model's)");
    assigned.insert(entry.name);
  }
  params.for_each([&](std::string_view name, double&) {
    if (assigned.count(std::string(name)) == 0)
      throw VehicleFileError(
          vehicle.file, vehicle.thrusters_line, std::string(name),
          "is missing: the generated model '" + std::string(Model::name) + "' needs it");
  });
  return params;
}

/// Throws VehicleFileError at the `thrusters:` line of `vehicle` when the thrusters of `params`
/// (the model's input matrix at q = 0, B = S(0)) cannot produce every body wrench axis (rank of
/// B below 6, the controller's threshold): no controller of Remora can run it.
template <class Model>
void check_thrusters_span_six_axes(const VehicleDescription& vehicle,
                                   const typename Model::Params& params) {
  typename Model::InputMatrix B;
  Model::input_matrix(params, Vector6::Zero(), &B);
  if (!B.allFinite())
    throw VehicleFileError(vehicle.file, vehicle.thrusters_line, "thrusters",
                           "the allocation matrix B = S(q = 0) is not finite");
  const Eigen::Index rank = allocation_inverse(B, kAllocationRankThreshold).rank;
  if (rank < 6)
    throw VehicleFileError(
        vehicle.file, vehicle.thrusters_line, "thrusters",
        "the thrusters cannot produce all six body wrench axes (the allocation matrix B = S(0) "
        "has rank " +
            std::to_string(rank) + " < 6)");
}

/// Reads the vehicle file at `path` for Model and checks it (params_from_vehicle,
/// check_thrusters_span_six_axes): what a scenario's `vehicle_file` is checked with when read.
template <class Model>
void check_vehicle_file_for(const std::string& path) {
  const VehicleDescription vehicle = read_vehicle_file(path);
  check_thrusters_span_six_axes<Model>(vehicle, params_from_vehicle<Model>(vehicle));
}

/// Params of Model from the vehicle file at `path` (params_from_vehicle), or the generated
/// defaults when `path` is empty.
template <class Model>
typename Model::Params params_from_vehicle_file(const std::string& path) {
  if (path.empty()) return typename Model::Params{};
  return params_from_vehicle<Model>(read_vehicle_file(path));
}

/// The thrusters' optional limits of a vehicle file, one entry per thruster in the
/// file's order; a thruster (or field) without them is ideal. Not model parameters: Params does
/// not hold them, the runtime's ThrusterBank does.
inline std::vector<ThrusterLimits> thruster_limits_from_vehicle(const VehicleDescription& vehicle) {
  std::vector<ThrusterLimits> limits(vehicle.thrusters.size());
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const auto& given = vehicle.thrusters[i].limits;
    if (!given) continue;
    if (given->max_forward) limits[i].max_forward = given->max_forward->value;
    if (given->max_reverse) limits[i].max_reverse = given->max_reverse->value;
    if (given->dead_zone) limits[i].dead_zone = given->dead_zone->value;
    if (given->time_constant) limits[i].time_constant = given->time_constant->value;
  }
  return limits;
}

}  // namespace remora
