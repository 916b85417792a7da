#include "render.h"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <array>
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

// The templates that other templates include, as {{>name}}: templates/<name>.mustache.
constexpr std::array<const char*, 1> kPartials = {"signature"};

// Where a signature is written, which fixes its Scalar, its qualification and its defaults.
enum class SignatureForm {
  definition,     // the template: Scalar, output pointers default to nullptr
  instantiation,  // an explicit instantiation for double: f<double>(...), no defaults
  model_member,   // a static member of Model: double, vehicle types qualified, defaults
};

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

// A declaration or call "head(a, b, c)tail" broken after its commas, continuation lines aligned
// after the opening parenthesis.
std::string break_call(std::size_t indent, const std::string& text) {
  CodeLayout layout;
  layout.indent = indent;
  layout.breakable_from = text.find('(') + 1;
  return break_code_line(text, layout);
}

// A section whose lines, once rendered, are laid out by `layout` (indent, the text after it); its
// blank lines are dropped. The tags may stand on lines of their own: the line breaks after the
// opening tag and before the closing one are blank lines, and so is the line kainjow mustache
// leaves for each section it skips (a false one or an empty list).
mu::data laid_out(std::string (*layout)(std::size_t, const std::string&)) {
  return mu::lambda2{[layout](const std::string& text, const mu::renderer& render) {
    std::istringstream lines(render(text));
    std::string out;
    for (std::string line; std::getline(lines, line);) {
      const std::size_t indent = line.find_first_not_of(' ');
      if (indent == std::string::npos) continue;
      if (!out.empty()) out += '\n';
      out += layout(indent, line.substr(indent));
    }
    return out;
  }};
}

// A line as it is.
std::string as_is(std::size_t indent, const std::string& text) {
  return std::string(indent, ' ') + text;
}

// A list of strings for the templates, each read as {{{.}}}.
mu::data strings_data(const std::vector<std::string>& strings) {
  mu::data list{mu::data::type::list};
  for (const std::string& s : strings) list.push_back(mu::data(s));
  return list;
}

mu::data statements_data(const std::vector<Statement>& statements) {
  mu::data list{mu::data::type::list};
  for (const Statement& st : statements) {
    mu::data d;
    d.set("lhs", st.lhs);
    d.set("rhs", st.rhs);
    list.push_back(d);
  }
  return list;
}

// One signature of a function as templates/signature.mustache writes it: the return type, and
// each parameter's type in `form`, its name and whether it is an output pointer.
mu::data signature_data(const FunctionSpec& f, SignatureForm form, const std::string& vehicle) {
  mu::data d;
  const OutputShape* returned = f.returned_output();
  d.set("return_type", returned == nullptr ? "void" : type_text(returned->type, form, vehicle));
  d.set("explicit", form == SignatureForm::instantiation);
  d.set("defaults", form != SignatureForm::instantiation);
  mu::data parameters{mu::data::type::list};
  for (std::size_t i = 0; i < f.arguments.size(); ++i) {
    const Argument& a = f.arguments[i];
    mu::data pd;
    pd.set("first", i == 0);
    pd.set("type", type_text(a.type, form, vehicle));
    pd.set("name", a.name);
    pd.set("output", a.role == ArgumentRole::output);
    parameters.push_back(pd);
  }
  d.set("parameters", parameters);
  return d;
}

// One form of a function (with trig or with q alone): its signatures where the templates write
// them, and its arguments as a call passes them on.
mu::data form_data(const FunctionSpec& form, const std::string& vehicle) {
  mu::data d;
  d.set("definition", signature_data(form, SignatureForm::definition, vehicle));
  d.set("instantiation", signature_data(form, SignatureForm::instantiation, vehicle));
  d.set("member", signature_data(form, SignatureForm::model_member, vehicle));
  mu::data arguments{mu::data::type::list};
  for (std::size_t i = 0; i < form.arguments.size(); ++i) {
    mu::data ad;
    ad.set("first", i == 0);
    ad.set("name", form.arguments[i].name);
    ad.set("trig", form.arguments[i].role == ArgumentRole::trig);
    arguments.push_back(ad);
  }
  d.set("arguments", arguments);
  return d;
}

mu::data inputs_data(const std::vector<BodyInput>& inputs) {
  mu::data list{mu::data::type::list};
  for (const BodyInput& in : inputs) {
    mu::data d;
    d.set("type", in.type);
    d.set("name", in.name);
    d.set("value", in.value);
    d.set("relative", in.relative);
    list.push_back(d);
  }
  return list;
}

mu::data outputs_data(const std::vector<OutputBody>& outputs) {
  mu::data list{mu::data::type::list};
  for (const OutputBody& o : outputs) {
    mu::data d;
    d.set("name", o.name);
    d.set("local", o.local);
    d.set("type", o.type);
    d.set("returned", o.returned);
    d.set("symmetric", o.symmetric);
    d.set("assignments", statements_data(o.assignments));
    d.set("mirrored", statements_data(o.mirrored));
    list.push_back(d);
  }
  return list;
}

mu::data body_data(const FunctionBody& body) {
  mu::data d;
  d.set("unused_arguments", strings_data(body.unused_arguments));
  d.set("inputs", inputs_data(body.inputs));
  d.set("num_temporaries", std::to_string(body.temporaries.size()));
  d.set("temporaries", statements_data(body.temporaries));
  d.set("outputs", outputs_data(body.outputs));
  return d;
}

// A function's data: the form whose body is emitted (it reads `trig`) and, when the function
// takes q, the form with q alone that computes trig and calls it.
mu::data function_data(const FunctionSpec& q_form, const FunctionBody& body,
                       const std::string& vehicle) {
  const FunctionSpec f = with_euler_trig(q_form);
  mu::data fd;
  fd.set("function", f.name);
  fd.set("doc_lines", lines_data(break_comment("/// ", one_line(f.doc), "/// ")));
  fd.set("ops_before", std::to_string(body.ops_before_cse));
  fd.set("ops_after", std::to_string(body.ops_after_cse));
  fd.set("num_temporaries", std::to_string(body.temporaries.size()));
  fd.set("body", body_data(body));
  const mu::data trig_form = form_data(f, vehicle);
  fd.set("trig_form", trig_form);
  mu::data forms{mu::data::type::list};
  forms.push_back(trig_form);
  if (f.arguments.size() != q_form.arguments.size()) {
    const mu::data q = form_data(q_form, vehicle);
    fd.set("coordinates", q_form.argument(ArgumentRole::coordinates)->name);
    fd.set("q_form", q);
    forms.push_back(q);
  }
  fd.set("forms", forms);
  return fd;
}

mu::data functions_data(const RenderInput& in) {
  const std::vector<FunctionSpec>& specs = *in.functions;
  const std::vector<FunctionBody>& bodies = in.bodies->functions;
  if (bodies.size() != specs.size()) throw std::logic_error("one body per function expected");
  mu::data functions{mu::data::type::list};
  for (std::size_t i = 0; i < specs.size(); ++i)
    functions.push_back(function_data(specs[i], bodies[i], in.vehicle->name));
  return functions;
}

mu::data params_data(const ModelSymbols& s) {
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
  return params;
}

mu::data derived_data(const ModelBodies& bodies) {
  mu::data derived{mu::data::type::list};
  for (std::size_t k = 0; k < bodies.derived_expressions.size(); ++k) {
    mu::data dd;
    dd.set("field", DerivedValues::field(k));
    dd.set("comment_lines",
           lines_data(break_comment("  /// ", bodies.derived_expressions[k], "  ///   ")));
    derived.push_back(dd);
  }
  return derived;
}

// The banner of one generated file (templates/banner.mustache), without its final line break.
std::string banner(const RenderInput& in, const std::string& template_name) {
  mu::data b;
  b.set("version", in.version);
  b.set("template", template_name);
  b.set("vehicle_file", one_line(in.vehicle_label));
  b.set("vehicle_sha256", in.vehicle_sha256);
  b.set("form", in.form);
  b.set("has_proof", !in.proof.empty());
  b.set("proof", in.proof);
  b.set("form_flag", in.form_flag);
  std::string text = render(fs::path(in.templates_dir) / "banner.mustache", b);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

// What the templates call on besides the data: the partials (kPartials) and the sections that
// lay out code: {{#code}} as it is, {{#call}} as calls or declarations, {{#statement}} as
// assignments.
void add_helpers(const std::string& templates_dir, mu::data* data) {
  for (const std::string name : kPartials) {
    // A partial stands inside a line: the line break that ends its file is not part of it.
    std::string text = read_text(fs::path(templates_dir) / (name + ".mustache"));
    if (!text.empty() && text.back() == '\n') text.pop_back();
    data->set(name, mu::partial{[text] { return text; }});
  }
  data->set("code", laid_out(&as_is));
  data->set("call", laid_out(&break_call));
  data->set("statement", laid_out(&break_statement));
}

// What every file's template reads: the model's data and the helpers.
mu::data model_data(const RenderInput& in) {
  const VehicleDescription& vehicle = *in.vehicle;
  const ModelBodies& bodies = *in.bodies;
  std::string upper = vehicle.name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  mu::data thrusters{mu::data::type::list};
  for (const auto& t : vehicle.thrusters) thrusters.push_back(mu::data("name", t.name));

  mu::data data;
  data.set("name", vehicle.name);
  data.set("vehicle_sha256", in.vehicle_sha256);
  data.set("version", in.version);
  data.set("upper_name", upper);
  data.set("num_params", std::to_string(in.symbols->table.size()));
  data.set("num_thrusters", std::to_string(vehicle.thrusters.size()));
  data.set("params", params_data(*in.symbols));
  data.set("thrusters", thrusters);
  data.set("functions", functions_data(in));
  data.set("derived", derived_data(bodies));
  data.set("num_derived", std::to_string(bodies.derived_expressions.size()));
  data.set("prepare", body_data(bodies.prepare));
  data.set("prepare_ops", std::to_string(bodies.prepare.ops_after_cse));
  data.set("prepare_ops_before", std::to_string(bodies.prepare.ops_before_cse));
  data.set("prepare_temporaries", std::to_string(bodies.prepare.temporaries.size()));
  data.set("num_costs", std::to_string(in.functions->size() + 1));
  data.set("num_functions", std::to_string(in.functions->size()));
  add_helpers(in.templates_dir, &data);
  return data;
}

}  // namespace

std::vector<RenderedFile> render_model(const RenderInput& in) {
  mu::data data = model_data(in);
  std::vector<RenderedFile> files;
  for (const std::string name : {"params.hpp", "model.hpp", "model.cpp"}) {
    data.set("banner", banner(in, name + ".mustache"));
    const fs::path path = fs::path(in.templates_dir) / (name + ".mustache");
    files.push_back({name, no_line_splices(render(path, data))});
  }
  return files;
}

}  // namespace remora::gen
