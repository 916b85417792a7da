// remora-gen VEHICLE.yaml --out DIR: derives M(q), H(q, qdot), S(q) of a vehicle by Lagrange's
// equations and emits C++ for it into DIR/<vehicle name>/ (equations.md §2; docs/model.md,
// "The generator").
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <vector>

#include "derivation.h"
#include "emit.h"
#include "expression_graph.h"
#include "output_files.h"
#include "remora/vehicle_file/data_dir.h"
#include "remora/vehicle_file/vehicle_file.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif
#ifndef REMORA_TEMPLATES_DIR
#define REMORA_TEMPLATES_DIR "templates"
#endif

namespace {

namespace fs = std::filesystem;

struct CommandLine {
  std::string vehicle_path, out_dir, source_root, expect_name;
  std::string templates_dir = remora::data_dir("templates", REMORA_TEMPLATES_DIR);
  std::string form = "factored";
  bool quiet = false, no_factoring = false, stop_before_rename = false, perturb = false;
  int dummy_symbols = 0;
};

void add_options(CLI::App& app, CommandLine* c) {
  app.add_option("vehicle", c->vehicle_path, "vehicle description file (YAML)")->required();
  app.add_option("--out", c->out_dir, "output folder; files go to OUT/<vehicle name>/")->required();
  app.add_option("--templates", c->templates_dir, "folder of the *.mustache templates")
      ->capture_default_str();
  app.add_option("--source-root", c->source_root,
                 "show the vehicle file in banners relative to this folder");
  app.add_option("--expect-name", c->expect_name,
                 "fail unless the file's name field is this (used by remora_add_vehicle)");
  app.add_flag("--quiet", c->quiet, "print nothing on success");
  app.add_option("--form", c->form,
                 "factored: Kirchhoff's body-frame form over shared intermediates, emitted where "
                 "it is proved equal to Lagrange's; expanded: Lagrange's expressions as derived")
      ->check(CLI::IsMember({"factored", "expanded"}))
      ->capture_default_str();
  app.add_flag("--no-factoring", c->no_factoring,
               "skip the Horner factoring of sums before CSE (to measure what it gains)");
  app.add_option("--dummy-symbols", c->dummy_symbols,
                 "create this many unused symbols first (tests that output does not depend on "
                 "GiNaC's symbol serials)")
      ->group("");  // hidden
  app.add_flag("--perturb-body-frame", c->perturb,
               "leave the Coriolis terms out of the body-frame form (tests that the proof fails "
               "and the expanded form is emitted)")
      ->group("");  // hidden
  app.add_flag("--stop-before-rename", c->stop_before_rename,
               "stop (SIGSTOP) once the outputs are staged under their temporary names, before "
               "any rename (tests kill it there)")
      ->group("");  // hidden
}

remora::gen::DerivedModel derive(const CommandLine& c, const remora::VehicleDescription& vehicle) {
  if (!c.expect_name.empty() && vehicle.name != c.expect_name)
    throw remora::VehicleFileError(
        c.vehicle_path, vehicle.name_line, "name",
        "is '" + vehicle.name + "' but the build names this vehicle '" + c.expect_name + "'");
  remora::gen::DerivationOptions derivation;
  derivation.form = c.form == "expanded" ? remora::gen::EmittedForm::expanded
                                         : remora::gen::EmittedForm::factored;
  if (c.perturb) derivation.perturbation = remora::gen::BodyFramePerturbation::drop_coriolis;
  remora::gen::DerivedModel model = remora::gen::derive_model(vehicle, derivation);
  for (const std::string& note : model.notes)
    std::cerr << "remora-gen: " << c.vehicle_path << ": " << note << "\n";
  return model;
}

remora::gen::EmitOptions emit_options(const CommandLine& c) {
  remora::gen::EmitOptions options;
  options.out_dir = c.out_dir;
  options.templates_dir = c.templates_dir;
  options.vehicle_label = c.source_root.empty() ? c.vehicle_path
                                                : fs::relative(fs::absolute(c.vehicle_path),
                                                               fs::absolute(c.source_root))
                                                      .generic_string();
  options.vehicle_sha256 = remora::gen::sha256_of_file(c.vehicle_path);
  options.version = REMORA_VERSION;
  options.factor_sums = !c.no_factoring;
  if (c.stop_before_rename) options.before_renames = [] { std::raise(SIGSTOP); };
  return options;
}

void print_report(const remora::VehicleDescription& vehicle, const remora::gen::DerivedModel& model,
                  const remora::gen::EmitReport& report, double derive_ms, double emit_ms) {
  fmt::print(
      "remora-gen: {} ({} thrusters, {} parameters): derived in {:.0f} ms, emitted in "
      "{:.0f} ms\n",
      vehicle.name, vehicle.thrusters.size(), model.symbols.table.size(), derive_ms, emit_ms);
  fmt::print("  {:<18} {:>12} {:>11} {:>12}\n", "function", "ops (tree)", "ops (CSE)",
             "temporaries");
  fmt::print("  form: {}\n", remora::gen::form_description(model));
  if (model.form == remora::gen::EmittedForm::factored)
    fmt::print("  proved: {}\n", remora::gen::proof_description(model));
  for (const auto& f : report.functions)
    fmt::print("  {:<18} {:>12} {:>11} {:>12}\n", f.name, f.ops_before_cse, f.ops_after_cse,
               f.temporaries);
  for (const auto& f : report.files) fmt::print("  wrote {}\n", f);
}

// Derives and emits the vehicle's model; the exit status (0, or that of the error).
int run(const CommandLine& c) try {
  for (int i = 0; i < c.dummy_symbols; ++i) GiNaC::realsymbol dummy("dummy" + std::to_string(i));
  std::vector<GiNaC::realsymbol> keep(static_cast<std::size_t>(c.dummy_symbols));

  const auto start = std::chrono::steady_clock::now();
  const remora::VehicleDescription vehicle = remora::read_vehicle_file(c.vehicle_path);
  const remora::gen::DerivedModel model = derive(c, vehicle);
  const auto derived = std::chrono::steady_clock::now();
  const remora::gen::EmitReport report = remora::gen::emit_model(vehicle, model, emit_options(c));
  const auto end = std::chrono::steady_clock::now();

  using ms = std::chrono::duration<double, std::milli>;
  if (!c.quiet)
    print_report(vehicle, model, report, ms(derived - start).count(), ms(end - derived).count());
  return 0;
} catch (const remora::VehicleFileError& e) {
  std::cerr << "remora-gen: error: " << e.what() << "\n";
  return 2;
} catch (const remora::gen::UnsupportedExpression& e) {
  std::cerr << "remora-gen: error: " << c.vehicle_path << ": cannot emit C++ for " << e.what()
            << "\n";
  return 3;
} catch (const std::exception& e) {
  std::cerr << "remora-gen: error: " << e.what() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) try {  // the try: nothing escapes main, even from the set-up
  CLI::App app{
      "remora-gen: derive a vehicle's equations of motion by Lagrange's equations and "
      "emit optimized C++ (Remora " REMORA_VERSION ")"};
  CommandLine command_line;
  add_options(app, &command_line);
  CLI11_PARSE(app, argc, argv);
  return run(command_line);
} catch (const std::exception& e) {
  std::cerr << "remora-gen: error: " << e.what() << "\n";
  return 1;
}
