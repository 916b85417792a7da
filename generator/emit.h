// Code emission, the generator's stages after the derivation (derivation.h) put together: the
// functions as data (function_spec.h), their bodies (function_body.h), the rendered files
// (render.h), written atomically (output_files.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "derivation.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora::gen {

struct EmitOptions {
  std::string out_dir;        // files go to out_dir/<vehicle name>/
  std::string templates_dir;  // holds *.mustache
  std::string vehicle_label;  // the vehicle file's path as the banner shows it
  std::string vehicle_sha256;
  std::string version;
  bool factor_sums = true;  // Horner-factor sums before CSE (factoring.h)
  /// Called once every output is staged under its temporary name, before any is renamed (a test
  /// stops the process there to kill it).
  std::function<void()> before_renames;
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

/// The banner's "Form:" line: the form asked for.
std::string form_description(const DerivedModel& model);
/// The banner's "Proved:" line (factored form only, else empty): which outputs the proof holds
/// for, and which are emitted expanded because it does not.
std::string proof_description(const DerivedModel& model);

/// Emits the model's files into options.out_dir/<vehicle name>/: all of them or, on failure,
/// none (an earlier output stays as it was).
EmitReport emit_model(const VehicleDescription& vehicle, const DerivedModel& model,
                      const EmitOptions& options);

}  // namespace remora::gen
