// Rendering: the Mustache data of a vehicle's model (kainjow mustache, logic-free templates in
// templates/) and the rendered text of each generated file. Every function signature is built
// here from its FunctionSpec (the argument types, names and roles), in each of the forms the
// templates need, and broken to at most kMaxColumns (line_breaking.h); so are the doc comments.
#pragma once

#include <string>
#include <vector>

#include "function_body.h"
#include "function_spec.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "symbols.h"

namespace remora::gen {

/// Where a signature is written, which fixes its Scalar, its qualification and its defaults.
enum class SignatureForm {
  definition,     // the template: Scalar, output pointers default to nullptr
  instantiation,  // an explicit instantiation for double: f<double>(...), no defaults
  model_member,   // a static member of Model: double, vehicle types qualified, defaults
};

/// The declaration of `f` in the given form, without the template head and without what follows
/// ") noexcept", on one line (line_breaking.h breaks it).
std::string signature(const FunctionSpec& f, SignatureForm form, const std::string& vehicle);

struct RenderInput {
  const VehicleDescription* vehicle = nullptr;
  const ModelSymbols* symbols = nullptr;
  const std::vector<FunctionSpec>* functions = nullptr;
  const ModelBodies* bodies = nullptr;  // one per function, and prepare
  std::string templates_dir;            // holds *.mustache
  std::string vehicle_label;            // the vehicle file's path as the banner shows it
  std::string vehicle_sha256;
  std::string version;
  std::string form;       // what the banner's "Form:" line says
  std::string proof;      // its "Proved:" line; none when empty
  std::string form_flag;  // " --form expanded" for its "Regenerate:" line, or empty
};

struct RenderedFile {
  std::string name;  // "params.hpp", "model.hpp", "model.cpp"
  std::string text;
};

/// The generated files of a model, in the order params.hpp, model.hpp, model.cpp. Throws
/// std::runtime_error naming the template when one is unreadable or invalid.
std::vector<RenderedFile> render_model(const RenderInput& input);

}  // namespace remora::gen
