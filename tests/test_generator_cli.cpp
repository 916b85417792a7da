// remora-gen as a user runs it: deterministic output, the committed generated/ in sync, and bad
// vehicle files refused with a message naming the file, the line and the field, a non-zero exit
// status, and no output file written or truncated.
#include <gtest/gtest.h>
#include "remora/vehicle_file/yaml_reader.h"
#include <cstring>
#include <chrono>
#include <cerrno>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/many_thrusters.h"
#include "cli/run_command.h"

namespace fs = std::filesystem;
using remora::test::gen_cmd;
using remora::test::line_at;
using remora::test::quoted;
using remora::test::read_file;
using remora::test::replace_first;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::write_file;

namespace {

const fs::path kSource = REMORA_SOURCE_DIR;
const fs::path kSeedVehicle = kSource / "generator/vehicles/micro_auv.yaml";
const std::vector<std::string> kFiles = {"params.hpp", "model.hpp", "model.cpp"};

std::string generate(const fs::path& vehicle, const fs::path& out, const std::string& extra = "") {
  return std::string("'") + REMORA_GEN + "' '" + vehicle.string() + "' --out '" + out.string() +
         "' --source-root '" + kSource.string() + "' --quiet " + extra;
}

TEST(GeneratorCli, SameInputSameBytesWhateverTheSymbolSerials) {
  ScratchDir dir("determinism");
  std::random_device entropy;
  const int dummies = 1 + static_cast<int>(entropy() % 997);
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path() / "a"), dir.path()).status, 0);
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path() / "b",
                                 "--dummy-symbols " + std::to_string(dummies)),
                        dir.path())
                .status,
            0);
  for (const auto& f : kFiles) {
    const std::string a = read_file(dir.path() / "a/micro_auv" / f);
    const std::string b = read_file(dir.path() / "b/micro_auv" / f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs between two runs (the second after " << dummies
                        << " dummy symbols): GiNaC's hash order reached the output";
  }
}

// `fixed: true` on a vehicle-file field folds its value into the code: the seed's centre of
// buoyancy is zero, so every r_B term vanishes from the functions and dynamics has fewer
// operations, while the field stays in Params (documented as having no effect).
TEST(GeneratorCli, FixedValuesAreFoldedAndTheirZerosVanish) {
  ScratchDir dir("fixed");
  const std::string seed = read_file(kSeedVehicle);
  const std::string from = "center_of_buoyancy: {value: [0, 0, 0], unit: m,";
  const std::size_t at = seed.find(from);
  ASSERT_NE(at, std::string::npos);
  std::string fixed = seed;
  fixed.replace(at, from.size(), "center_of_buoyancy: {value: [0, 0, 0], unit: m, fixed: true,");
  write_file(dir.path() / "micro_auv.yaml", fixed);
  ASSERT_EQ(
      run_command(generate(dir.path() / "micro_auv.yaml", dir.path() / "fixed"), dir.path()).status,
      0);
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path() / "seed"), dir.path()).status, 0);
  const std::string folded = read_file(dir.path() / "fixed/micro_auv/model.hpp");
  const std::string seed_model = read_file(dir.path() / "seed/micro_auv/model.hpp");
  EXPECT_NE(seed_model.find("p.r_B_y"), std::string::npos) << "the seed reads r_B at run time";
  for (const char* field : {"p.r_B_x", "p.r_B_y", "p.r_B_z"})
    EXPECT_EQ(folded.find(field), std::string::npos) << field << " was not folded";
  const auto dynamics_ops = [](const std::string& model) {
    std::smatch m;
    const std::regex cost("FunctionCost\\{\"dynamics\", ([0-9]+),");
    const bool found = std::regex_search(model, m, cost);
    return found ? std::stol(m[1]) : -1L;
  };
  EXPECT_GT(dynamics_ops(folded), 0);
  EXPECT_LT(dynamics_ops(folded), dynamics_ops(seed_model));
  const std::string params = read_file(dir.path() / "fixed/micro_auv/params.hpp");
  EXPECT_NE(params.find("— fixed: folded into"), std::string::npos);
}

// Any value can be fixed, not only those GiNaC reads as exact rationals: 2.5 kg, 0.048 N s/m and
// 0.01 m are folded as the very doubles the file gives. Each literal the generator writes for
// them parses back to the file's double, and their parameters are no longer read at run time.
TEST(GeneratorCli, AnyFiniteFixedValueIsFoldedAsTheSameDouble) {
  ScratchDir dir("fixed-doubles");
  std::string vehicle = read_file(kSeedVehicle);
  const std::pair<std::string, std::string> edits[] = {
      {"mass: {value: 2.5, unit: kg,", "mass: {value: 2.5, unit: kg, fixed: true,"},
      {"surge: {value: 0.048, unit: N s/m,", "surge: {value: 0.048, unit: N s/m, fixed: true,"},
      {"center_of_buoyancy: {value: [0, 0, 0], unit: m,",
       "center_of_buoyancy: {value: [0, 0, 0.01], unit: m, fixed: true,"}};
  for (const auto& [from, to] : edits) {
    const std::size_t at = vehicle.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    vehicle.replace(at, from.size(), to);
  }
  write_file(dir.path() / "micro_auv.yaml", vehicle);
  const auto r =
      run_command(generate(dir.path() / "micro_auv.yaml", dir.path() / "out"), dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string model = read_file(dir.path() / "out/micro_auv/model.hpp");
  for (const char* field : {"p.m ", "p.m)", "p.X_u ", "p.X_u)", "p.r_B_z"})
    EXPECT_EQ(model.find(field), std::string::npos) << field << " was not folded";
  std::set<double> literals;
  const std::regex literal("Scalar\\(([-+0-9.eE]+)\\)");
  for (auto it = std::sregex_iterator(model.begin(), model.end(), literal);
       it != std::sregex_iterator(); ++it)
    literals.insert(std::stod((*it)[1]));
  for (const double value : {2.5, 0.048, 0.01})
    EXPECT_EQ(literals.count(value), 1U) << "no literal of the fixed value " << value;
}

// The generator's algebra combines fixed constants exactly before they become doubles (a
// product, a common factor's inverse): a fixed value must be 0 or within [1e-100, 1e100] in
// magnitude, and one outside is refused at its line, before anything is derived.
TEST(GeneratorCli, AFixedValueBeyondTheFoldableRangeIsRefusedAtItsLine) {
  ScratchDir dir("fixed-range");
  for (const char* value : {"1e-310", "-1e-101", "1e101"}) {
    std::string vehicle = read_file(kSeedVehicle);
    const std::string from = "center_of_buoyancy: {value: [0, 0, 0], unit: m,";
    const std::size_t at = vehicle.find(from);
    ASSERT_NE(at, std::string::npos);
    vehicle.replace(
        at, from.size(),
        std::string("center_of_buoyancy: {value: [0, ") + value + ", 0], unit: m, fixed: true,");
    const int line = 1 + static_cast<int>(std::count(
                             vehicle.begin(), vehicle.begin() + static_cast<long>(at), '\n'));
    write_file(dir.path() / "micro_auv.yaml", vehicle);
    const auto r =
        run_command(generate(dir.path() / "micro_auv.yaml", dir.path() / "out"), dir.path());
    EXPECT_EQ(r.status, 2) << value;
    EXPECT_NE(r.err.find("micro_auv.yaml:" + std::to_string(line) +
                         ": field 'hydrostatics.center_of_buoyancy.value': a fixed value must be "
                         "0 or of magnitude within [1e-100, 1e+100]"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir.path() / "out/micro_auv/model.hpp")) << value;
  }
}

// The generator's cost grows about linearly with the number of thrusters (S's columns are
// derived thruster by thruster, the proof evaluates without rescanning its point, and the sums
// of S tau are too long to search for common pairs): a 1000-thruster vehicle is derived, proved
// and emitted. It took more than 100 s before; the bound is a guard against a hang, the cost
// itself is measured by the benchmarks (docs/performance.md).
TEST(GeneratorCli, AThousandThrustersAreDerivedProvedAndEmitted) {
  ScratchDir dir("thousand-thrusters");
  write_file(dir.path() / "micro_auv.yaml",
             remora::test::many_thruster_vehicle(read_file(kSeedVehicle), 1000));
  const auto r = run_command(
      "timeout 300 " + generate(dir.path() / "micro_auv.yaml", dir.path() / "out"), dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(read_file(dir.path() / "out/micro_auv/params.hpp").find("kNumThrusters = 1000;"),
            std::string::npos);
  const std::string model = read_file(dir.path() / "out/micro_auv/model.hpp");
  EXPECT_NE(model.find("random points: M H S qddot tau_gen\n"), std::string::npos)
      << "every output proved equal to Lagrange's";
}

// The cost the generator records for a function in kFunctionCosts: {ops, ops before CSE}.
std::pair<long, long> function_cost(const std::string& model_hpp, const std::string& function) {
  std::smatch m;
  const std::regex cost("FunctionCost\\{\"" + function + "\", ([0-9]+), ([0-9]+),");
  if (!std::regex_search(model_hpp, m, cost)) return {-1, -1};
  return {std::stol(m[1]), std::stol(m[2])};
}

// The default form is Kirchhoff's body-frame form, emitted because the generator proved it equal
// to Lagrange's; `--form expanded` emits Lagrange's expressions as derived. The banner says which.
// The factored form must cost fewer operations in each function the closed loop calls.
TEST(GeneratorCli, FactoredFormIsProvedAndCheaperThanTheExpandedForm) {
  ScratchDir dir("form");
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path() / "factored"), dir.path()).status, 0);
  const auto expanded_run =
      run_command(generate(kSeedVehicle, dir.path() / "expanded", "--form expanded"), dir.path());
  ASSERT_EQ(expanded_run.status, 0) << expanded_run.err;
  const std::string factored = read_file(dir.path() / "factored/micro_auv/model.hpp");
  const std::string expanded = read_file(dir.path() / "expanded/micro_auv/model.hpp");
  EXPECT_NE(factored.find("\n// Form:         factored: Kirchhoff's equations in body velocities "
                          "(remora-gen --form)\n// Proved:       equal to Lagrange's at 4 exact "
                          "random points: M H S qddot tau_gen\n"),
            std::string::npos);
  EXPECT_NE(expanded.find("\n// Form:         expanded: Lagrange's equations as derived "
                          "(remora-gen --form)\n// Regenerate:"),
            std::string::npos);
  EXPECT_NE(expanded.find("--out DIR --form expanded\n"), std::string::npos);
  for (const char* f : {"dynamics", "inverse_dynamics", "forward_dynamics", "input_matrix"}) {
    const long ops_factored = function_cost(factored, f).first;
    const long ops_expanded = function_cost(expanded, f).first;
    EXPECT_GT(ops_factored, 0) << f;
    EXPECT_LT(ops_factored, ops_expanded) << f;
  }
}

// Where the proof fails, the output is emitted in the expanded form and remora-gen says so. A
// hidden flag leaves the Coriolis terms out of the body-frame form: M and S do not contain them
// and stay factored; H, qddot and tau_gen do, and fall back, each with a message naming it.
TEST(GeneratorCli, WhereTheProofFailsTheExpandedFormIsEmittedWithAMessage) {
  ScratchDir dir("fallback");
  const auto r = run_command(
      generate(kSeedVehicle, dir.path() / "perturbed", "--perturb-body-frame"), dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* output : {"H", "qddot", "tau_gen"})
    EXPECT_NE(r.err.find(std::string("the body-frame form of ") + output + " is not Lagrange's"),
              std::string::npos)
        << output << "\n"
        << r.err;
  for (const char* output : {"M", "S"})
    EXPECT_EQ(r.err.find(std::string("the body-frame form of ") + output + " is not"),
              std::string::npos)
        << output << "\n"
        << r.err;
  ASSERT_EQ(
      run_command(generate(kSeedVehicle, dir.path() / "expanded", "--form expanded"), dir.path())
          .status,
      0);
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path() / "factored"), dir.path()).status, 0);
  const std::string perturbed = read_file(dir.path() / "perturbed/micro_auv/model.hpp");
  const std::string expanded = read_file(dir.path() / "expanded/micro_auv/model.hpp");
  const std::string factored = read_file(dir.path() / "factored/micro_auv/model.hpp");
  EXPECT_NE(perturbed.find("\n// Proved:       equal to Lagrange's at 4 exact random points: M S; "
                           "expanded: H qddot tau_gen\n"),
            std::string::npos);
  // The emitted H is Lagrange's expression: the same tree as the expanded form's, not the
  // factored one's; M is the factored one's.
  EXPECT_EQ(function_cost(perturbed, "bias_vector").second,
            function_cost(expanded, "bias_vector").second);
  EXPECT_NE(function_cost(perturbed, "bias_vector").second,
            function_cost(factored, "bias_vector").second);
  EXPECT_EQ(function_cost(perturbed, "mass_matrix").second,
            function_cost(factored, "mass_matrix").second);
}

TEST(GeneratorCli, AnUnknownFormIsRefused) {
  ScratchDir dir("unknown_form");
  const auto r = run_command(generate(kSeedVehicle, dir.path(), "--form kirchhoff"), dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--form"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "micro_auv"));
}

TEST(GeneratorCli, BannerNamesGeneratorTemplateAndVehicleButNoDate) {
  ScratchDir dir("banner");
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path()), dir.path()).status, 0);
  const std::string text = read_file(dir.path() / "micro_auv/model.hpp");
  EXPECT_NE(text.find("GENERATED FILE — do not edit by hand"), std::string::npos);
  EXPECT_NE(text.find("templates/model.hpp.mustache"), std::string::npos);
  EXPECT_NE(text.find("// Vehicle file: generator/vehicles/micro_auv.yaml\n"), std::string::npos);
  std::smatch hash;
  ASSERT_TRUE(std::regex_search(text, hash, std::regex("\n// Its sha256: +([0-9a-f]{64})\n")))
      << "the banner must give the vehicle file's SHA-256 on its own line";
  const auto sum = run_command("sha256sum '" + kSeedVehicle.string() + "'", dir.path());
  ASSERT_EQ(sum.status, 0);
  EXPECT_EQ(sum.out.substr(0, 64), hash[1].str());
  EXPECT_FALSE(std::regex_search(text, std::regex("20[0-9][0-9]-[01][0-9]-[0-3][0-9]")))
      << "the banner must carry no date";
}

TEST(GeneratorCli, CommittedGeneratedFolderIsInSync) {
  ScratchDir dir("sync");
  ASSERT_EQ(run_command(generate(kSeedVehicle, dir.path()), dir.path()).status, 0);
  for (const auto& f : kFiles) {
    EXPECT_TRUE(read_file(dir.path() / "micro_auv" / f) ==
                read_file(kSource / "generated/micro_auv" / f))
        << "generated/micro_auv/" << f
        << " differs from what remora-gen emits now; refresh it with "
           "`cmake --build build --target update_generated` and commit the result";
  }
}

// --- layout of the generated code, for every vehicle the build generates -------------------------

constexpr std::size_t kMaxColumns = 100;  // the longest line the generated code may have

// Columns of a UTF-8 line: its code points (the banner and comments hold "—" and "§").
std::size_t columns(const std::string& line) {
  std::size_t n = 0;
  for (const char c : line)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

struct VehicleCase {
  std::string name;
  fs::path file;
};

// The generated function definitions of model.hpp: each from the end of the previous one (so that
// the comments above it belong to it) to its closing brace.
struct FunctionText {
  std::string name;
  std::string head;  // the declaration, from "template <typename Scalar>" to the opening brace
  std::string text;  // comments above, head and body
};

std::vector<FunctionText> functions_of(const std::string& model_hpp) {
  std::vector<FunctionText> functions;
  const std::string marker = "\ntemplate <typename Scalar>\n";
  std::size_t previous_end = model_hpp.find("kFunctionCosts");
  for (std::size_t pos = model_hpp.find(marker); pos != std::string::npos;
       pos = model_hpp.find(marker, pos + 1)) {
    const std::size_t line = pos + marker.size();
    if (model_hpp.compare(line, 6, "using ") == 0 || model_hpp.compare(line, 7, "struct ") == 0 ||
        model_hpp.compare(line, 6, "class ") == 0)
      continue;
    const std::size_t brace = model_hpp.find(" {\n", line);
    const std::size_t end = model_hpp.find("\n}\n", line);
    if (brace == std::string::npos || end == std::string::npos) break;
    FunctionText f;
    const std::size_t paren = model_hpp.find('(', line);
    const std::size_t space = model_hpp.rfind(' ', paren);
    f.name = model_hpp.substr(space + 1, paren - space - 1);
    f.head = model_hpp.substr(pos + 1, brace - pos);
    f.text = model_hpp.substr(previous_end, end + 3 - previous_end);
    functions.push_back(f);
    previous_end = end + 3;
  }
  return functions;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
    ++n;
  return n;
}

class GeneratedCode : public ::testing::TestWithParam<VehicleCase> {
 protected:
  static void SetUpTestSuite() { dir_ = new ScratchDir("layout"); }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // The files remora-gen writes for the vehicle of the test, generated once per vehicle.
  std::string file(const std::string& name) {
    const fs::path folder = dir_->path() / GetParam().name;
    if (!fs::exists(folder)) {
      const auto r = run_command(generate(GetParam().file, dir_->path()), dir_->path());
      EXPECT_EQ(r.status, 0) << r.err;
    }
    return read_file(folder / name);
  }
  static ScratchDir* dir_;
};
ScratchDir* GeneratedCode::dir_ = nullptr;

TEST_P(GeneratedCode, EveryLineFitsInOneHundredColumns) {
  for (const auto& f : kFiles) {
    const std::string text = file(f);
    ASSERT_FALSE(text.empty()) << f;
    const std::vector<std::string> lines = lines_of(text);
    for (std::size_t i = 0; i < lines.size(); ++i)
      EXPECT_LE(columns(lines[i]), kMaxColumns)
          << GetParam().name << "/" << f << ":" << i + 1 << ": " << lines[i];
  }
}

TEST_P(GeneratedCode, EachFunctionCommentsItsCostsOnce) {
  const std::string model = file("model.hpp");
  // The functions with a body: prepare and the eight model functions in their form that takes
  // the angles' trig. The others (euler_trig, the eight forms with q alone) compute the trig and
  // call: no cost comment of their own.
  std::vector<FunctionText> functions, calls;
  for (const FunctionText& f : functions_of(model))
    (count_of(f.text, "// Total ops: ") > 0 ? functions : calls).push_back(f);
  ASSERT_EQ(functions.size(), count_of(model, "    FunctionCost{\""))
      << "one definition per kFunctionCosts entry";
  ASSERT_EQ(functions.size(), 9u);  // prepare and the eight model functions
  ASSERT_EQ(calls.size(), 9u);      // euler_trig and the eight forms with q alone
  for (const FunctionText& f : calls) {
    EXPECT_EQ(count_of(f.text, "Intermediate terms"), 0u) << f.name << ":\n" << f.text;
    const bool a_model_function =
        std::any_of(functions.begin(), functions.end(),
                    [&f](const FunctionText& g) { return g.name == f.name; });
    EXPECT_TRUE(f.name == "euler_trig" || a_model_function) << f.name;
  }
  for (const FunctionText& f : functions) {
    EXPECT_EQ(count_of(f.text, "// Intermediate terms ("), 1u) << f.name << ":\n" << f.text;
    EXPECT_EQ(count_of(f.text, "// Total ops: "), 1u) << f.name;
    const std::regex total("// Total ops: [0-9]+ \\(before CSE: [0-9]+\\)");
    EXPECT_TRUE(std::regex_search(f.text, total)) << f.name;
  }
  EXPECT_EQ(count_of(model, "Intermediate terms"), functions.size())
      << "no comment on intermediate terms outside the functions";
}

TEST_P(GeneratedCode, OutputPointersDefaultToNullptr) {
  const std::string model = file("model.hpp");
  const std::regex pointer("\\* const (\\w+)( = nullptr)?[,)]");
  std::vector<std::string> heads;
  for (const FunctionText& f : functions_of(model)) heads.push_back(f.head);
  // Model's members, which forward to the templates.
  for (std::size_t pos = model.find("\n  static "); pos != std::string::npos;
       pos = model.find("\n  static ", pos + 1)) {
    if (model.compare(pos + 10, 10, "constexpr ") == 0) continue;
    heads.push_back(model.substr(pos + 1, model.find(" {\n", pos) - pos));
  }
  // prepare, euler_trig and eight templates in two forms (with the angles' trig, with q alone);
  // Model's euler_trig and its eight members in two forms.
  ASSERT_EQ(heads.size(), 35u);
  std::size_t outputs = 0;
  for (const std::string& head : heads)
    for (auto m = std::sregex_iterator(head.begin(), head.end(), pointer);
         m != std::sregex_iterator(); ++m) {
      ++outputs;
      EXPECT_TRUE((*m)[2].matched) << "output " << (*m)[1] << " has no default in:\n" << head;
    }
  // M, H, S, M H S, tau_gen, qddot: in both forms, in the templates and in Model.
  EXPECT_EQ(outputs, 2u * 2u * 8u);
  // An explicit instantiation may not repeat a default argument.
  EXPECT_EQ(count_of(file("model.cpp"), "nullptr"), 0u);
}

// The text of the parenthesised group opening at `open`, or empty when unbalanced.
std::string group_at(const std::string& line, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < line.size(); ++i) {
    if (line[i] == '(') ++depth;
    if (line[i] == ')' && --depth == 0) return line.substr(open, i - open + 1);
  }
  return "";
}

TEST_P(GeneratedCode, NoCompoundBaseIsPrintedTwiceInAProduct) {
  for (const auto& f : kFiles) {
    const std::vector<std::string> lines = lines_of(file(f));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const std::string& line = lines[i];
      for (std::size_t open = line.find('('); open != std::string::npos;
           open = line.find('(', open + 1)) {
        const std::string group = group_at(line, open);
        if (group.size() < 3 || group.find(' ') == std::string::npos) continue;  // not compound
        EXPECT_NE(line.compare(open + group.size(), 3 + group.size(), " * " + group), 0)
            << GetParam().name << "/" << f << ":" << i + 1 << " multiplies " << group
            << " by itself: " << line;
      }
    }
  }
}

TEST_P(GeneratedCode, CommentsCiteNoIssueNumbers) {
  const std::regex issue("issue\\s*#?[0-9]", std::regex::icase);
  for (const auto& f : kFiles)
    EXPECT_FALSE(std::regex_search(file(f), issue)) << GetParam().name << "/" << f;
}

TEST_P(GeneratedCode, SameBytesWhateverTheSymbolSerials) {
  ScratchDir dir("determinism-" + GetParam().name);
  ASSERT_EQ(
      run_command(generate(GetParam().file, dir.path(), "--dummy-symbols 313"), dir.path()).status,
      0);
  for (const auto& f : kFiles)
    EXPECT_TRUE(read_file(dir.path() / GetParam().name / f) == file(f))
        << GetParam().name << "/" << f << " differs between two runs";
}

INSTANTIATE_TEST_SUITE_P(
    Vehicles, GeneratedCode,
    ::testing::Values(VehicleCase{"micro_auv", kSource / "generator/vehicles/micro_auv.yaml"},
                      VehicleCase{"bluerov2_heavy",
                                  kSource / "generator/vehicles/bluerov2_heavy.yaml"},
                      VehicleCase{"tilted_auv", kSource / "tests/vehicles/tilted_auv.yaml"}),
    [](const ::testing::TestParamInfo<VehicleCase>& info) { return info.param.name; });

// Every source, script and document of the project (history belongs in git, not in the tree).
TEST(ProjectSources, CommentsCiteNoIssueNumbers) {
  const std::regex issue("issue\\s*#?[0-9]", std::regex::icase);
  std::vector<fs::path> files = {kSource / "README.md", kSource / "CMakeLists.txt"};
  for (const char* folder : {"generator", "templates", "generated", "runtime", "tests", "cmake",
                             "examples", "docs", ".ci"})
    for (const auto& e : fs::recursive_directory_iterator(kSource / folder))
      if (e.is_regular_file()) files.push_back(e.path());
  for (const fs::path& file : files) {
    const std::vector<std::string> lines = lines_of(read_file(file));
    for (std::size_t i = 0; i < lines.size(); ++i)
      EXPECT_FALSE(std::regex_search(lines[i], issue))
          << file.string() << ":" << i + 1 << ": " << lines[i]
          << " (history belongs in git; cite docs/equations.md or the paper's equation instead)";
  }
}

// --- bad input -------------------------------------------------------------------------------

struct BadCase {
  std::string name;
  std::string from;  // text of the seed file to replace (first occurrence)
  std::string to;
  std::string field;    // expected in the message
  int line_offset = 0;  // the error's line, relative to the line of the replaced text
};

class GeneratorBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(GeneratorBadInput, RefusedWithFileLineAndFieldAndNothingWritten) {
  const BadCase& c = GetParam();
  ScratchDir dir("bad-" + c.name);
  const std::string seed = read_file(kSeedVehicle);
  ASSERT_NE(seed.find(c.from), std::string::npos) << "test case no longer matches the seed file";
  const std::string bad = replace_first(seed, c.from, c.to);
  const fs::path vehicle = dir.path() / "bad_vehicle.yaml";
  write_file(vehicle, bad);

  // An earlier good output must survive untouched, and nothing new may appear.
  const fs::path out = dir.path() / "out";
  fs::create_directories(out / "micro_auv");
  write_file(out / "micro_auv/model.hpp", "earlier output\n");

  const auto r = run_command(generate(vehicle, out), dir.path());
  EXPECT_NE(r.status, 0);
  const int line = line_at(seed, seed.find(c.from)) + c.line_offset;
  EXPECT_NE(r.err.find("bad_vehicle.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field '" + c.field), std::string::npos) << r.err;
  if (c.name != "missing_field") {  // a missing key is reported at its parent's line
    EXPECT_NE(r.err.find(":" + std::to_string(line) + ":"), std::string::npos)
        << "expected line " << line << " in: " << r.err;
  }
  EXPECT_EQ(read_file(out / "micro_auv/model.hpp"), "earlier output\n");
  std::vector<std::string> present;
  for (const auto& e : fs::recursive_directory_iterator(out)) present.push_back(e.path().string());
  EXPECT_EQ(present.size(), 2u) << "only the folder and the earlier file may exist";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GeneratorBadInput,
    ::testing::Values(
        BadCase{"missing_field",
                "  volume: {value: 2.58e-3, unit: m^3,    source: \"Table 1: V (dry volume)\"}\n",
                "", "hydrostatics.volume"},
        BadCase{"wrong_type", "mass: {value: 2.5,", "mass: {value: heavy,",
                "rigid_body.mass.value"},
        BadCase{"negative_mass", "mass: {value: 2.5,", "mass: {value: -2.5,", "rigid_body.mass"},
        BadCase{"negative_volume", "volume: {value: 2.58e-3,", "volume: {value: -2.58e-3,",
                "hydrostatics.volume"},
        BadCase{"zero_direction",
                "direction: {value: [0, 0, 1], source: \"eq. (18): vertical, body +z\"}",
                "direction: {value: [0, 0, 0], source: \"zero\"}", "thrusters[3].direction"},
        BadCase{"non_finite_direction",
                "direction: {value: [0, 0, 1], source: \"eq. (18): vertical, body +z\"}",
                "direction: {value: [0, .nan, 1], source: \"nan\"}", "thrusters[3].direction"},
        BadCase{"duplicate_thruster", "- name: s2", "- name: s1", "thrusters[1].name"},
        BadCase{"unknown_key", "rigid_body:\n", "rigid_body:\n  colour: yellow\n",
                "rigid_body.colour", 1}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(GeneratorCli, UnreadableVehicleFileIsAnError) {
  ScratchDir dir("unreadable");
  const auto r =
      run_command(generate(dir.path() / "no_such_vehicle.yaml", dir.path() / "out"), dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no_such_vehicle.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out/micro_auv"));
}

TEST(GeneratorCli, BuildRefusesAFileWhoseNameDiffersFromTheTarget) {
  ScratchDir dir("name");
  const auto r =
      run_command(generate(kSeedVehicle, dir.path() / "out", "--expect-name other"), dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("field 'name'"), std::string::npos) << r.err;
  // FILE:LINE of the file's own `name:` line, found here by reading the file.
  std::istringstream lines(read_file(kSeedVehicle));
  int line = 0, name_line = 0;
  for (std::string text; name_line == 0 && std::getline(lines, text);) {
    ++line;
    if (text.rfind("name:", 0) == 0) name_line = line;
  }
  ASSERT_GT(name_line, 0);
  EXPECT_NE(r.err.find(kSeedVehicle.string() + ":" + std::to_string(name_line) + ":"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out/micro_auv"));
}

// The dot-files in `folder` (the generator's temporaries are `.<file>.<pid>.XXXXXX` and
// `.<file>.old.<pid>.XXXXXX`).
std::vector<std::string> hidden_files(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename().string()[0] == '.') names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(GeneratorCli, TemporariesOfAKilledRunAreRemovedByTheNextRun) {
  ScratchDir dir("killed");
  const fs::path out = dir.path() / "out", folder = out / "micro_auv";
  ASSERT_EQ(run_command(generate(kSeedVehicle, out), dir.path()).status, 0);
  ASSERT_TRUE(hidden_files(folder).empty());
  std::vector<std::string> first;
  first.reserve(kFiles.size());
  for (const auto& f : kFiles) first.push_back(read_file(folder / f));
  // A second run, stopped once its outputs are staged, then killed with SIGKILL: a real kill of
  // a real process, at the one moment its temporaries exist.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string vehicle = kSeedVehicle.string(), out_dir = out.string();
    execl(REMORA_GEN, REMORA_GEN, vehicle.c_str(), "--out", out_dir.c_str(), "--quiet",
          "--stop-before-rename", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(status)) << "remora-gen ended (status " << status << ") before staging";
  const std::vector<std::string> left = hidden_files(folder);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  // Each output: its staged new text and its old version, named after the killed process.
  ASSERT_EQ(left.size(), 2 * kFiles.size()) << ::testing::PrintToString(left);
  const std::string pid_text = std::to_string(pid);
  for (const auto& f : kFiles) {
    const std::string escaped = std::regex_replace(f, std::regex("\\."), "\\.");
    const std::regex staged("\\." + escaped + "\\.(old\\.)?" + pid_text + "\\.[A-Za-z0-9]{6}");
    EXPECT_EQ(std::count_if(left.begin(), left.end(),
                            [&](const std::string& n) { return std::regex_match(n, staged); }),
              2)
        << f << " in " << ::testing::PrintToString(left);
  }
  EXPECT_EQ(hidden_files(folder), left) << "the killed run left its temporaries";
  // A temporary of a writer still running is not touched: this test process is alive.
  const std::string live = ".model.hpp." + std::to_string(::getpid()) + ".abc123";
  write_file(folder / live, "a live writer's temporary");
  // The next run writes whole files and removes what the dead one left.
  const auto next = run_command(generate(kSeedVehicle, out), dir.path());
  ASSERT_EQ(next.status, 0) << next.err;
  EXPECT_EQ(hidden_files(folder), std::vector<std::string>{live});
  for (std::size_t i = 0; i < kFiles.size(); ++i)
    EXPECT_TRUE(read_file(folder / kFiles[i]) == first[i]) << kFiles[i];
}

// ---------------------------------------------------------------------------------------------
// remora-gen: adversarial vehicle files; whatever is accepted compiles

struct AdversarialVehicle {
  std::string name;
  std::vector<std::pair<std::string, std::string>> edits;  // (from, to) on the seed file
  bool accepted;
  std::string vehicle;  // the `name:` of the accepted file (its output folder)
};

void PrintTo(const AdversarialVehicle& c, std::ostream* os) { *os << c.name; }

class GeneratorAdversarial : public ::testing::TestWithParam<AdversarialVehicle> {};

TEST_P(GeneratorAdversarial, RefusedWithFileLineOrAcceptedAndCompiles) {
  const AdversarialVehicle& c = GetParam();
  ScratchDir dir("adversarial-" + c.name);
  std::string text = read_file(kSeedVehicle);
  for (const auto& [from, to] : c.edits) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text = replace_first(text, from, to);
  }
  const fs::path file = dir.path() / "v.yaml";
  write_file(file, text);
  const fs::path out = dir.path() / "out";
  const auto r = run_command(gen_cmd(file, out), dir.path());
  if (!c.accepted) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(
        r.err.find("v.yaml:" + std::to_string(line_at(text, "\nname:") + 1) + ": field 'name'"),
        std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
    return;
  }
  ASSERT_EQ(r.status, 0) << r.err;
  const auto compiled =
      run_command("g++ -std=gnu++17 -fsyntax-only -Wall -Werror -I " + quoted(out) +
                      " -I /usr/include/eigen3 " + quoted(out / c.vehicle / "model.cpp"),
                  dir.path());
  EXPECT_EQ(compiled.status, 0) << compiled.err;
}

const std::string kMassSource = R"(source: "Table 1: m_1")";

INSTANTIATE_TEST_SUITE_P(
    Cases, GeneratorAdversarial,
    ::testing::Values(
        AdversarialVehicle{"source_ending_in_backslash",
                           {{kMassSource, R"(source: "Table 1: m_1\\")"}},
                           true,
                           "micro_auv"},
        AdversarialVehicle{"source_with_newlines_and_comment_ends",
                           {{kMassSource, R"(source: "a\nb */ /* c\r\nd ??/")"}},
                           true,
                           "micro_auv"},
        AdversarialVehicle{"source_with_trigraph_at_the_end",
                           {{kMassSource, R"(source: "m_1 ??/")"}},
                           true,
                           "micro_auv"},
        AdversarialVehicle{"name_Params", {{"name: micro_auv", "name: Params"}}, true, "Params"},
        AdversarialVehicle{"name_Model", {{"name: micro_auv", "name: Model"}}, true, "Model"},
        AdversarialVehicle{"name_Scalar", {{"name: micro_auv", "name: Scalar"}}, true, "Scalar"},
        AdversarialVehicle{"name_sin", {{"name: micro_auv", "name: sin"}}, true, "sin"},
        AdversarialVehicle{"name_128_characters",
                           {{"name: micro_auv", "name: " + std::string(128, 'v')}},
                           true,
                           std::string(128, 'v')},
        AdversarialVehicle{"name_std", {{"name: micro_auv", "name: std"}}, false, ""},
        AdversarialVehicle{"name_Eigen", {{"name: micro_auv", "name: Eigen"}}, false, ""},
        AdversarialVehicle{"name_remora", {{"name: micro_auv", "name: remora"}}, false, ""},
        AdversarialVehicle{"name_NAN", {{"name: micro_auv", "name: NAN"}}, false, ""},
        AdversarialVehicle{"name_errno", {{"name: micro_auv", "name: errno"}}, false, ""},
        AdversarialVehicle{"name_EIGEN_STRONG_INLINE",
                           {{"name: micro_auv", "name: EIGEN_STRONG_INLINE"}},
                           false,
                           ""},
        AdversarialVehicle{"name_EDOM", {{"name: micro_auv", "name: EDOM"}}, false, ""},
        AdversarialVehicle{"name_linux", {{"name: micro_auv", "name: linux"}}, false, ""},
        AdversarialVehicle{"name_over_255_characters",
                           {{"name: micro_auv", "name: " + std::string(300, 'v')}},
                           false,
                           ""}),
    [](const ::testing::TestParamInfo<AdversarialVehicle>& info) { return info.param.name; });

TEST(GeneratorBadFile, DevZeroIsRefusedQuicklyWithExitStatus2) {
  ScratchDir dir("gen-dev-zero");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command("timeout 60 " + gen_cmd("/dev/zero", dir.path() / "out"), dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/zero:"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
}

TEST(GeneratorBadFile, HugeFileIsRefusedWithExitStatus2) {
  ScratchDir dir("gen-huge");
  write_file(dir.path() / "huge.yaml",
             read_file(kSeedVehicle) + "# " + std::string(remora::kMaxInputFileBytes, 'x') + "\n");
  const auto r = run_command(gen_cmd(dir.path() / "huge.yaml", dir.path() / "out"), dir.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("limit"), std::string::npos) << r.err;
}

TEST(GeneratorOutput, FullDiskLeavesNoTemporaryAndNoTruncatedFile) {
  ScratchDir dir("gen-full-disk");
  const fs::path small = dir.path() / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs (needs root): " << std::strerror(errno);
  const auto r = run_command(gen_cmd(kSeedVehicle, small), dir.path());
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(small))
    if (e.is_regular_file()) left.push_back(e.path().string());
  ::umount(small.c_str());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(GeneratorOutput, RenameThatCannotSucceedReplacesNoFile) {
  ScratchDir dir("gen-rename");
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(run_command(gen_cmd(kSeedVehicle, out), dir.path()).status, 0);
  write_file(out / "micro_auv/params.hpp", "old params\n");
  write_file(out / "micro_auv/model.hpp", "old model\n");
  fs::remove(out / "micro_auv/model.cpp");
  fs::create_directories(out / "micro_auv/model.cpp");  // the last rename would fail
  const auto r = run_command(gen_cmd(kSeedVehicle, out), dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("model.cpp"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(out / "micro_auv/params.hpp"), "old params\n");
  EXPECT_EQ(read_file(out / "micro_auv/model.hpp"), "old model\n");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out / "micro_auv")) files += e.is_regular_file();
  EXPECT_EQ(files, 2u) << "no temporary is left";
}

}  // namespace
