// Rendering: the Mustache data of a vehicle's model (kainjow mustache, logic-free templates in
// templates/) and the rendered text of each generated file. The templates write every function's
// shape: its signatures (templates/signature.mustache), its output guards, braces and comments,
// and the declarations of its statements. The data are names, types, flags and the (lhs, rhs)
// pairs of the bodies (function_body.h). Two sections of the data lay out what they enclose:
// {{#call}} breaks each line as a call or declaration, {{#statement}} as an assignment, to at
// most kMaxColumns (line_breaking.h); the doc comments are broken here.
#pragma once

#include <string>
#include <vector>

#include "function_body.h"
#include "function_spec.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "symbols.h"

namespace remora::gen {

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
