#include "emit.h"

#include <filesystem>

#include "function_body.h"
#include "function_spec.h"
#include "output_files.h"
#include "render.h"

namespace remora::gen {

namespace fs = std::filesystem;

EmitReport emit_model(const VehicleDescription& vehicle, const DerivedModel& model,
                      const EmitOptions& options) {
  const std::vector<FunctionSpec> functions = model_functions(model);
  const ModelBodies bodies = print_function_bodies(model.symbols, functions, options.factor_sums);

  RenderInput input;
  input.vehicle = &vehicle;
  input.symbols = &model.symbols;
  input.functions = &functions;
  input.bodies = &bodies;
  input.templates_dir = options.templates_dir;
  input.vehicle_label = options.vehicle_label;
  input.vehicle_sha256 = options.vehicle_sha256;
  input.version = options.version;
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
                                bodies.functions[i].ops_after_cse, bodies.functions[i].temporaries});
  report.functions.push_back({"prepare", bodies.prepare.ops_before_cse,
                              bodies.prepare.ops_after_cse, bodies.prepare.temporaries});
  for (const OutputFile& f : files) report.files.push_back(f.path.string());
  return report;
}

}  // namespace remora::gen
