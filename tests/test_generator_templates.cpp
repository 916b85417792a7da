// The templates' side of the generator (render.h), on the seed vehicle: the sections that lay out
// the code they enclose ({{#code}}, {{#statement}}, {{#call}}), the signature partial, and the
// shape the templates give each function body.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "derivation.h"
#include "function_body.h"
#include "function_spec.h"
#include "line_breaking.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "render.h"

namespace {

namespace fs = std::filesystem;
using namespace remora::gen;

// The seed vehicle derived once, with its functions and their bodies.
struct Seed {
  remora::VehicleDescription vehicle =
      remora::read_vehicle_file(REMORA_SOURCE_DIR "/generator/vehicles/micro_auv.yaml");
  DerivedModel model = derive_model(vehicle);
  std::vector<FunctionSpec> functions = model_functions(model);
  ModelBodies bodies =
      print_function_bodies(model.symbols, functions, model.emitted.bindings, /*factor_sums=*/true);
};

const Seed& seed() {
  static const Seed s;
  return s;
}

std::vector<RenderedFile> render_with(const fs::path& templates_dir) {
  const Seed& s = seed();
  RenderInput in;
  in.vehicle = &s.vehicle;
  in.symbols = &s.model.symbols;
  in.functions = &s.functions;
  in.bodies = &s.bodies;
  in.templates_dir = templates_dir.string();
  in.vehicle_label = "micro_auv.yaml";
  in.vehicle_sha256 = "0";
  in.version = "test";
  in.form = "factored";
  return render_model(in);
}

std::string text_of(const std::vector<RenderedFile>& files, const std::string& name) {
  for (const RenderedFile& f : files)
    if (f.name == name) return f.text;
  ADD_FAILURE() << "no " << name;
  return "";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A copy of the repository's templates, with `replaced` written over some of them.
class TemplateFolder {
 public:
  explicit TemplateFolder(const std::vector<std::pair<std::string, std::string>>& replaced)
      : dir_(fs::temp_directory_path() /
             ("remora_templates_" +
              std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir_);
    fs::copy(REMORA_SOURCE_DIR "/templates", dir_);
    for (const auto& [name, text] : replaced) std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  ~TemplateFolder() { fs::remove_all(dir_); }
  TemplateFolder(const TemplateFolder&) = delete;
  TemplateFolder& operator=(const TemplateFolder&) = delete;
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

// Whether `line` starts the definition of prepare or of one of `functions`.
bool starts_definition(const std::string& line, const std::vector<FunctionSpec>& functions) {
  if (line.rfind("DerivedParams<Scalar> prepare(", 0) == 0) return true;
  for (const FunctionSpec& f : functions)
    if (line.find(" " + f.name + "(") != std::string::npos && line[0] != ' ') return true;
  return false;
}

TEST(GeneratorTemplates, EveryBodyHasItsGuardsCommentsAndNoBlankLine) {
  const Seed& s = seed();
  const std::vector<std::string> lines =
      lines_of(text_of(render_with(REMORA_SOURCE_DIR "/templates"), "model.hpp"));
  // Inside a definition (from its "noexcept {" to the "}" that closes it) no line is blank: a
  // section over an empty list or a false one leaves nothing.
  enum class At { outside, signature, body } at = At::outside;
  int bodies = 0, guards = 0, intermediate_comments = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (at == At::outside && lines[i - 1] == "template <typename Scalar>" &&
        starts_definition(line, s.functions))
      at = At::signature;
    if (at == At::signature) {
      const std::string end = "noexcept {";
      if (line.size() >= end.size() &&
          line.compare(line.size() - end.size(), end.size(), end) == 0) {
        at = At::body;
        ++bodies;
      }
      continue;
    }
    if (at != At::body) continue;
    if (line == "}") {
      at = At::outside;
      continue;
    }
    EXPECT_FALSE(line.empty()) << "a blank line in body " << bodies;
    if (line.find(" != nullptr) {") != std::string::npos) ++guards;
    if (line.rfind("  // Intermediate terms (", 0) == 0) ++intermediate_comments;
  }
  EXPECT_EQ(at, At::outside);
  // prepare, and each function in its two forms (with trig, with q alone: each takes q).
  EXPECT_EQ(bodies, 1 + 2 * static_cast<int>(s.functions.size()));
  int pointer_outputs = 0;
  for (const FunctionSpec& f : s.functions)
    for (const OutputShape& o : f.outputs) pointer_outputs += o.returned ? 0 : 1;
  EXPECT_EQ(guards, pointer_outputs);
  EXPECT_EQ(intermediate_comments, 1 + static_cast<int>(s.functions.size()));
}

TEST(GeneratorTemplates, SectionsLayOutTheLinesTheyEnclose) {
  const std::string sum = "x = " + std::string(40, 'a') + " + " + std::string(40, 'b') + " + " +
                          std::string(40, 'c') + ";";
  const TemplateFolder folder({{"model.cpp.mustache",
                                "{{#code}}\n"
                                "\n"
                                "a\n"
                                "{{#functions}}{{/functions}}\n"
                                "{{#no_such_section}}\n"
                                "b\n"
                                "{{/no_such_section}}\n"
                                "  c\n"
                                "{{/code}}\n"
                                "{{#statement}}    " +
                                    sum +
                                    "{{/statement}}\n"
                                    "{{#functions}}\n"
                                    "{{#trig_form}}\n"
                                    "{{#call}}{{#member}}{{>signature}}{{/member}};{{/call}}\n"
                                    "{{/trig_form}}\n"
                                    "{{/functions}}\n"}});
  const std::string text = text_of(render_with(folder.path()), "model.cpp");
  const std::string expected_head = "a\n  c\n" + break_statement(4, sum) + "\n";
  ASSERT_EQ(text.compare(0, expected_head.size(), expected_head), 0) << text;
  ASSERT_NE(break_statement(4, sum).find('\n'), std::string::npos);  // it was broken

  // The first function's Model member signature, broken after its commas and aligned after
  // its parenthesis.
  const std::vector<std::string> lines = lines_of(text.substr(expected_head.size()));
  ASSERT_GE(lines.size(), 2U);
  const std::string head = "void mass_matrix(";
  EXPECT_EQ(lines[0].compare(0, head.size(), head), 0) << lines[0];
  std::string joined = lines[0];
  for (std::size_t i = 1; i < lines.size() && lines[i - 1].back() != ';'; ++i) {
    EXPECT_EQ(lines[i].find_first_not_of(' '), head.size()) << lines[i];
    joined += " " + lines[i].substr(head.size());
  }
  EXPECT_EQ(joined,
            "void mass_matrix(const remora::micro_auv::PreparedParams<double>& prepared, "
            "const Vector6<double>& q, const remora::micro_auv::EulerTrig<double>& trig, "
            "Matrix6<double>* const M = nullptr);");
  for (const std::string& line : lines) EXPECT_LE(columns(line), kMaxColumns) << line;
}

TEST(GeneratorTemplates, AMissingPartialIsAnErrorThatNamesIt) {
  const TemplateFolder folder({});
  fs::remove(folder.path() / "signature.mustache");
  try {
    render_with(folder.path());
    FAIL() << "rendered without templates/signature.mustache";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("signature.mustache"), std::string::npos) << e.what();
  }
}

}  // namespace
