#include "remora/app/vehicle_registry.h"

#include <stdexcept>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "remora/app/dynamics_command.h"
#include "remora/app/runner.h"

namespace remora {

namespace {

template <class Model>
DrawPreview draw_of(const Scenario& s) {
  const auto perturbed =
      perturb_parameters(params_from_vehicle_file<Model>(s.vehicle_file), s.uncertainty);
  return DrawPreview{perturbed.draw, perturbed.angles};
}

template <class Model>
BuiltInVehicle entry() {
  return BuiltInVehicle{Model::name,          thruster_names_of<Model>(),
                        &run_vehicle<Model>,  &evaluate_dynamics_lines<Model>,
                        &draw_of<Model>,      &describe_model<Model>,
                        &check_vehicle_file_for<Model>};
}

}  // namespace

const std::vector<BuiltInVehicle>& built_in_vehicles() {
  static const std::vector<BuiltInVehicle> table = {
      entry<micro_auv::Model>(),
      entry<bluerov2_heavy::Model>(),
  };
  return table;
}

const BuiltInVehicle& built_in_vehicle(std::string_view name) {
  for (const BuiltInVehicle& v : built_in_vehicles())
    if (v.name == name) return v;
  throw std::invalid_argument("unknown vehicle '" + std::string(name) +
                              "': built in are " + built_in_vehicle_names());
}

std::string built_in_vehicle_names() {
  std::string names;
  for (const BuiltInVehicle& v : built_in_vehicles())
    names += (names.empty() ? "" : ", ") + std::string(v.name);
  return names;
}

}  // namespace remora
