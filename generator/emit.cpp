#include "emit.h"

#include <fmt/format.h>

#include <filesystem>

#include "function_body.h"
#include "function_spec.h"
#include "output_files.h"
#include "render.h"

namespace remora::gen {

namespace fs = std::filesystem;

std::string form_description(const DerivedModel& model) {
  return model.form == EmittedForm::expanded
             ? "expanded: Lagrange's equations as derived (remora-gen --form)"
             : "factored: Kirchhoff's equations in body velocities (remora-gen --form)";
}

std::string proof_description(const DerivedModel& model) {
  if (model.form == EmittedForm::expanded) return "";
  std::string proved, expanded;
  for (const OutputProof& p : model.proof.outputs) (p.equal ? proved : expanded) += " " + p.output;
  std::string text = fmt::format("equal to Lagrange's at {} exact random points:{}",
                                 model.proof.points, proved.empty() ? " none" : proved);
  if (!expanded.empty()) text += "; expanded:" + expanded;
  return text;
}

EmitReport emit_model(const VehicleDescription& vehicle, const DerivedModel& model,
                      const EmitOptions& options) {
  const std::vector<FunctionSpec> functions = model_functions(model);
  const ModelBodies bodies =
      print_function_bodies(model.symbols, functions, model.emitted.bindings, options.factor_sums);

  RenderInput input;
  input.vehicle = &vehicle;
  input.symbols = &model.symbols;
  input.functions = &functions;
  input.bodies = &bodies;
  input.templates_dir = options.templates_dir;
  input.vehicle_label = options.vehicle_label;
  input.vehicle_sha256 = options.vehicle_sha256;
  input.version = options.version;
  input.form = form_description(model);
  input.proof = proof_description(model);
  if (model.form == EmittedForm::expanded) input.form_flag = " --form expanded";
  const std::vector<RenderedFile> rendered = render_model(input);

  const fs::path folder = fs::path(options.out_dir) / vehicle.name;
  std::vector<OutputFile> files;
  files.reserve(rendered.size());
  for (const RenderedFile& r : rendered) files.push_back({folder / r.name, r.text});
  fs::create_directories(folder);
  write_files_atomically(files, options.before_renames);

  EmitReport report;
  for (std::size_t i = 0; i < functions.size(); ++i)
    report.functions.push_back({functions[i].name, bodies.functions[i].ops_before_cse,
                                bodies.functions[i].ops_after_cse,
                                bodies.functions[i].temporaries.size()});
  report.functions.push_back({"prepare", bodies.prepare.ops_before_cse,
                              bodies.prepare.ops_after_cse, bodies.prepare.temporaries.size()});
  for (const OutputFile& f : files) report.files.push_back(f.path.string());
  return report;
}

}  // namespace remora::gen
