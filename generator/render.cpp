#include "render.h"

#include <kainjow/mustache.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "line_breaking.h"
#include "parameter_hoisting.h"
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
  // The data pushed onto a context here, not by mu::context's constructor, which calls the
  // virtual push() while it constructs (clang-analyzer-optin.cplusplus.VirtualCall).
  mu::context<std::string> context;
  context.push(&data);
  std::string out = tmpl.render(context);
  if (!tmpl.is_valid())
    throw std::runtime_error(template_path.string() + ": " + tmpl.error_message());
  return out;
}

// Text pasted into a // comment: no line break or other control character may reach it, and
// no "??" (a trigraph before C++17: "??/" is a backslash). A backslash ending a comment line is
// handled for the whole file by no_line_splices().
std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  for (std::size_t at = s.find("??"); at != std::string::npos; at = s.find("??", at + 2))
    s.insert(at + 1, " ");
  return s;
}

// A // comment line ending in a backslash would continue onto the next line of code: such a
// line gets a '.' after the backslash (text from the vehicle file, e.g. a source ending in '\').
std::string no_line_splices(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && line.compare(first, 2, "//") == 0) {
      const auto last = line.find_last_not_of(" \t");
      if (last != std::string::npos && line[last] == '\\') line = line.substr(0, last + 1) + '.';
    }
    out += line;
    out += '\n';
  }
  if (!text.empty() && text.back() != '\n' && !out.empty()) out.pop_back();
  return out;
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
  const std::string qualifier = form == SignatureForm::model_member && is_vehicle_type(type)
                                    ? "remora::" + vehicle + "::"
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

// "a, b, c": a function's arguments as a call passes them on; with trig_from_q, its `trig` as
// euler_trig(q).
std::string call_arguments(const FunctionSpec& f, bool trig_from_q) {
  std::string text;
  for (const Argument& a : f.arguments) {
    if (!text.empty()) text += ", ";
    if (trig_from_q && a.role == ArgumentRole::trig)
      text += "euler_trig(" + f.argument(ArgumentRole::coordinates)->name + ")";
    else
      text += a.name;
  }
  return text;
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
  const std::vector<FunctionBody>& bodies = in.bodies->functions;
  if (bodies.size() != specs.size()) throw std::logic_error("one body per function expected");

  mu::data functions{mu::data::type::list};
  for (std::size_t i = 0; i < specs.size(); ++i) {
    // The body is the form that reads `trig`; the form with q alone computes it and calls that.
    const FunctionSpec& q_form = specs[i];
    const FunctionSpec f = with_euler_trig(q_form);
    const FunctionBody& body = bodies[i];
    const std::string& v = vehicle.name;
    // One form's texts, under `prefix`: its definition's head, its explicit instantiations, and
    // the Model member that forwards to it.
    const auto set_form = [&](mu::data& fd, const std::string& prefix, const FunctionSpec& form) {
      fd.set(prefix + "definition",
             break_call(0, signature(form, SignatureForm::definition, v) + " noexcept {"));
      fd.set(prefix + "instantiation",
             break_call(
                 0, "template " + signature(form, SignatureForm::instantiation, v) + " noexcept;"));
      fd.set(prefix + "extern_instantiation",
             break_call(0, "extern template " + signature(form, SignatureForm::instantiation, v) +
                               " noexcept;"));
      fd.set(prefix + "model_member",
             break_call(
                 2, "static " + signature(form, SignatureForm::model_member, v) + " noexcept {"));
      fd.set(prefix + "model_forward",
             break_call(4, "return remora::" + v + "::" + f.name + "<double>(" +
                               call_arguments(form, /*trig_from_q=*/false) + ");"));
    };
    mu::data fd;
    const bool has_q_form = f.arguments.size() != q_form.arguments.size();
    fd.set("has_q_form", has_q_form);
    if (has_q_form) {
      set_form(fd, "q_", q_form);
      fd.set("q_body", break_call(2, "return " + f.name + "(" +
                                         call_arguments(f, /*trig_from_q=*/true) + ");"));
    }
    set_form(fd, "", f);
    fd.set("function", f.name);
    fd.set("doc_lines", lines_data(break_comment("/// ", one_line(f.doc), "/// ")));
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
        " — " + (p.source.empty() ? std::string("no source given") : one_line(p.source)) +
        (p.fixed ? " — fixed: folded into the generated code, changing it here has no effect" : "");
    mu::data pd;
    pd.set("name", p.name);
    pd.set("literal", scalar_literal(p.value));
    std::string unit;  // a C string literal's contents
    for (char c : one_line(p.unit)) {
      if (c == '"' || c == '\\') unit += '\\';
      unit += c;
    }
    pd.set("unit", unit);
    pd.set("comment_lines", lines_data(break_comment("  /// ", comment, "  ///   ")));
    params.push_back(pd);
  }
  mu::data derived{mu::data::type::list};
  for (std::size_t k = 0; k < in.bodies->derived_expressions.size(); ++k) {
    mu::data dd;
    dd.set("field", DerivedValues::field(k));
    dd.set("comment_lines",
           lines_data(break_comment("  /// ", in.bodies->derived_expressions[k], "  ///   ")));
    derived.push_back(dd);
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
    b.set("vehicle_file", one_line(in.vehicle_label));
    b.set("vehicle_sha256", in.vehicle_sha256);
    b.set("form", in.form);
    b.set("has_proof", !in.proof.empty());
    b.set("proof", in.proof);
    b.set("form_flag", in.form_flag);
    std::string text = render(tdir / "banner.mustache", b);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  };
  std::vector<RenderedFile> files;
  for (const std::string name : {"params.hpp", "model.hpp", "model.cpp"}) {
    mu::data data;
    data.set("banner", banner(name + ".mustache"));
    data.set("name", vehicle.name);
    data.set("vehicle_sha256", in.vehicle_sha256);
    data.set("version", in.version);
    data.set("upper_name", upper);
    data.set("num_params", std::to_string(s.table.size()));
    data.set("num_thrusters", std::to_string(vehicle.thrusters.size()));
    data.set("params", params);
    data.set("thrusters", thrusters);
    data.set("functions", functions);
    data.set("derived", derived);
    data.set("num_derived", std::to_string(in.bodies->derived_expressions.size()));
    data.set("prepare_body", in.bodies->prepare.text);
    data.set("prepare_ops", std::to_string(in.bodies->prepare.ops_after_cse));
    data.set("prepare_ops_before", std::to_string(in.bodies->prepare.ops_before_cse));
    data.set("prepare_temporaries", std::to_string(in.bodies->prepare.temporaries));
    data.set("num_costs", std::to_string(specs.size() + 1));
    data.set("num_functions", std::to_string(specs.size()));
    files.push_back({name, no_line_splices(render(tdir / (name + ".mustache"), data))});
  }
  return files;
}

}  // namespace remora::gen
