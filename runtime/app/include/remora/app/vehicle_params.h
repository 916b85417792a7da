// Filling a generated model's Params from a vehicle file at run time (no regeneration): the file
// must have the model's structure — the same thrusters, by name and order — and its values
// replace the defaults. Structure is fixed at generation; values are not.
#pragma once

#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vector>

#include "remora/control/thrusters.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora {

/// Params of Model with the values of `vehicle`. Throws VehicleFileError naming the file and the
/// field when the structure differs from the generated model's.
template <class Model>
typename Model::Params params_from_vehicle(const VehicleDescription& vehicle) {
  if (static_cast<int>(vehicle.thrusters.size()) != Model::num_thrusters)
    throw VehicleFileError(vehicle.file, 0, "thrusters",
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
      throw VehicleFileError(vehicle.file, 0, entry.name,
                             "is not a parameter of the generated model '" +
                                 std::string(Model::name) +
                                 "' (thruster names must match the generated model's)");
    assigned.insert(entry.name);
  }
  params.for_each([&](std::string_view name, double&) {
    if (assigned.count(std::string(name)) == 0)
      throw VehicleFileError(vehicle.file, 0, std::string(name),
                             "is missing: the generated model '" + std::string(Model::name) +
                                 "' needs it");
  });
  return params;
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
