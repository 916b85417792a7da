// The built-in vehicles: the generated models the application is compiled with, looked up by the
// name a scenario's `vehicle:` field or a `--model` option gives. The table in
// vehicle_registry.cpp is the only place of the application that names a vehicle; adding one is
// a remora_add_vehicle() line in CMake and a line in that table.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace remora {

/// A parameter draw, without the Params it perturbed.
struct DrawPreview {
  std::vector<ParameterDraw> parameters;
  std::vector<AngleDraw> angles;
};

/// What the application can do with one built-in generated model, type-erased.
struct BuiltInVehicle {
  std::string_view name;                    // the model's name (its vehicle file's `name:`)
  std::string_view vehicle_sha256;          // of the vehicle file it was generated from
  std::string_view generator_version;       // of the remora-gen that generated it
  std::vector<std::string> thruster_names;  // in tau order
  /// The closed loop of a scenario on this vehicle (runner.h run_vehicle).
  RunResult (*run)(const Scenario& scenario, const RunOptions& options);
  /// `remora dynamics`: JSON lines in, M, H, S, qddot out (dynamics_command.h); the values of
  /// `vehicle_file` (same structure) when it is not empty. Returns the number of bad lines.
  int (*evaluate_dynamics)(const std::string& vehicle_file, std::istream& in, std::ostream& out,
                           std::ostream& err);
  /// The draw `scenario`'s uncertainty gives this vehicle's (scenario vehicle_file or built-in)
  /// parameters, without a simulation.
  DrawPreview (*draw)(const Scenario& scenario);
  /// `remora model`: op counts and one evaluation (dynamics_command.h).
  void (*describe)(const std::string& vehicle_file, std::ostream& out);
  /// Reads a vehicle file meant for this model and checks that it fits (same thrusters) and that
  /// its thrusters span the six wrench axes; throws VehicleFileError (vehicle_params.h).
  void (*check_vehicle_file)(const std::string& path);
  /// Scenarios on this vehicle several at once in SIMD lanes (runner.h run_scenarios_in_lanes).
  bool (*run_lanes)(const LaneSource& next, const LaneSink& done, const LaneFailure& failed,
                    const RunOptions& options);
};

/// Every built-in vehicle, the paper's micro-AUV first.
const std::vector<BuiltInVehicle>& built_in_vehicles();

/// The built-in vehicle called `name`. Throws std::invalid_argument naming it and the built-in
/// ones when there is none.
const BuiltInVehicle& built_in_vehicle(std::string_view name);

/// "micro_auv, bluerov2_heavy": for messages.
std::string built_in_vehicle_names();

/// `remora --version`: "remora VERSION", then per built-in vehicle its name, the SHA-256 of the
/// vehicle file it was generated from and the remora-gen version (the generated banner's); one
/// line each, no final newline.
std::string version_report();

}  // namespace remora
