// Code emission: CSE'd, printed function bodies rendered through the Mustache templates in
// templates/, written atomically (temporary file, then rename) so that a failed run never leaves
// a half-written or truncated output.
#pragma once

#include <string>
#include <vector>

#include "energies.h"
#include "kinematics.h"
#include "lagrange.h"
#include "symbols.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora::gen {

struct DerivedModel {
  ModelSymbols symbols;
  Kinematics kinematics;
  Energies energies;
  GeneralizedForces forces;
  EquationsOfMotion eom;
  GiNaC::matrix qddot;  // structured forward dynamics
};

/// The whole derivation of spec §2 for one vehicle.
DerivedModel derive_model(const VehicleDescription& vehicle);

struct EmitOptions {
  std::string out_dir;        // files go to out_dir/<vehicle name>/
  std::string templates_dir;  // holds *.mustache
  std::string vehicle_label;  // the vehicle file's path as the banner shows it
  std::string vehicle_sha256;
  std::string version;
  bool factor_sums = true;  // Horner-factor sums before CSE (factoring.h)
};

struct FunctionReport {
  std::string name;
  long ops_before_cse;
  long ops_after_cse;
  std::size_t temporaries;
};

struct EmitReport {
  std::vector<std::string> files;  // written, in order
  std::vector<FunctionReport> functions;
};

EmitReport emit_model(const VehicleDescription& vehicle, const DerivedModel& model,
                      const EmitOptions& options);

/// SHA-256 of a file's bytes, lower-case hex.
std::string sha256_of_file(const std::string& path);

}  // namespace remora::gen
