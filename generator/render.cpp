#include "render.h"

#include <kainjow/mustache.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "line_breaking.h"
#include "printer.h"

namespace remora::gen {

namespace fs = std::filesystem;
namespace mu = kainjow::mustache;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read template " + path.string());
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string render(const fs::path& template_path, const mu::data& data) {
  mu::mustache tmpl(read_text(template_path));
  if (!tmpl.is_valid())
    throw std::runtime_error(template_path.string() + ": " + tmpl.error_message());
  std::string out = tmpl.render(data);
  if (!tmpl.is_valid())
    throw std::runtime_error(template_path.string() + ": " + tmpl.error_message());
  return out;
}

// One comment line: no line breaks may reach a // comment.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// A list of {"line": ...} for the templates.
mu::data lines_data(const std::vector<std::string>& lines) {
  mu::data list{mu::data::type::list};
  for (const std::string& l : lines) list.push_back(mu::data("line", l));
  return list;
}

std::string type_text(ValueType type, SignatureForm form, const std::string& vehicle) {
  std::string scalar = form == SignatureForm::definition ? "Scalar" : "double";
  if (type == ValueType::scalar) return scalar;
  const std::string qualifier =
      form == SignatureForm::model_member && is_vehicle_type(type) ? "remora::" + vehicle + "::"
                                                                   : "";
  return qualifier + type_name(type) + "<" + scalar + ">";
}

std::string argument_text(const Argument& a, SignatureForm form, const std::string& vehicle) {
  const std::string type = type_text(a.type, form, vehicle);
  if (a.role != ArgumentRole::output) return "const " + type + "& " + a.name;
  const bool defaults = form != SignatureForm::instantiation;
  return type + "* const " + a.name + (defaults ? " = nullptr" : "");
}

// A declaration or call "head(a, b, c)tail" broken after its commas, continuation lines aligned
// after the opening parenthesis.
std::string break_call(std::size_t indent, const std::string& text) {
  CodeLayout layout;
  layout.indent = indent;
  layout.breakable_from = text.find('(') + 1;
  return break_code_line(text, layout);
}

}  // namespace

std::string signature(const FunctionSpec& f, SignatureForm form, const std::string& vehicle) {
  const OutputShape* returned = f.returned_output();
  std::string text = returned == nullptr ? "void" : type_text(returned->type, form, vehicle);
  text += " " + f.name + (form == SignatureForm::instantiation ? "<double>(" : "(");
  for (std::size_t i = 0; i < f.arguments.size(); ++i)
    text += (i == 0 ? "" : ", ") + argument_text(f.arguments[i], form, vehicle);
  return text + ")";
}

std::vector<RenderedFile> render_model(const RenderInput& in) {
  const VehicleDescription& vehicle = *in.vehicle;
  const ModelSymbols& s = *in.symbols;
  const std::vector<FunctionSpec>& specs = *in.functions;
  const std::vector<FunctionBody>& bodies = *in.bodies;
  if (bodies.size() != specs.size()) throw std::logic_error("one body per function expected");

  mu::data functions{mu::data::type::list};
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const FunctionSpec& f = specs[i];
    const FunctionBody& body = bodies[i];
    const std::string& v = vehicle.name;
    std::string forward;
    for (std::size_t k = 0; k < f.arguments.size(); ++k)
      forward += (k == 0 ? "" : ", ") + f.arguments[k].name;
    mu::data fd;
    fd.set("function", f.name);
    fd.set("doc_lines", lines_data(break_comment("/// ", one_line(f.doc), "/// ")));
    fd.set("definition", break_call(0, signature(f, SignatureForm::definition, v) + " noexcept {"));
    fd.set("instantiation", break_call(0, "template " +
                                              signature(f, SignatureForm::instantiation, v) +
                                              " noexcept;"));
    fd.set("extern_instantiation",
           break_call(0, "extern template " + signature(f, SignatureForm::instantiation, v) +
                             " noexcept;"));
    fd.set("model_member", break_call(2, "static " + signature(f, SignatureForm::model_member, v) +
                                             " noexcept {"));
    fd.set("model_forward", break_call(4, "return remora::" + v + "::" + f.name + "<double>(" +
                                              forward + ");"));
    fd.set("body", body.text);
    fd.set("ops_before", std::to_string(body.ops_before_cse));
    fd.set("ops_after", std::to_string(body.ops_after_cse));
    fd.set("num_temporaries", std::to_string(body.temporaries));
    functions.push_back(fd);
  }

  mu::data params{mu::data::type::list};
  for (const Parameter& p : s.table) {
    const std::string comment =
        "[" + (p.unit.empty() ? std::string("-") : one_line(p.unit)) + "] " + one_line(p.meaning) +
        " — " + (p.source.empty() ? std::string("no source given") : one_line(p.source));
    mu::data pd;
    pd.set("name", p.name);
    pd.set("literal", scalar_literal(p.value));
    pd.set("comment_lines", lines_data(break_comment("  /// ", comment, "  ///   ")));
    params.push_back(pd);
  }
  mu::data thrusters{mu::data::type::list};
  for (const auto& t : vehicle.thrusters) thrusters.push_back(mu::data("name", t.name));

  std::string upper = vehicle.name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));

  const fs::path tdir = in.templates_dir;
  auto banner = [&](const std::string& template_name) {
    mu::data b;
    b.set("version", in.version);
    b.set("template", template_name);
    b.set("vehicle_file", in.vehicle_label);
    b.set("vehicle_sha256", in.vehicle_sha256);
    std::string text = render(tdir / "banner.mustache", b);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  };
  std::vector<RenderedFile> files;
  for (const std::string name : {"params.hpp", "model.hpp", "model.cpp"}) {
    mu::data data;
    data.set("banner", banner(name + ".mustache"));
    data.set("name", vehicle.name);
    data.set("upper_name", upper);
    data.set("num_params", std::to_string(s.table.size()));
    data.set("num_thrusters", std::to_string(vehicle.thrusters.size()));
    data.set("params", params);
    data.set("thrusters", thrusters);
    data.set("functions", functions);
    data.set("num_functions", std::to_string(specs.size()));
    files.push_back({name, render(tdir / (name + ".mustache"), data)});
  }
  return files;
}

}  // namespace remora::gen
