// `remora dynamics` as a user runs it: JSON lines in, M, H, S, qddot out, checked against the
// hand-written Newton–Euler oracle; malformed lines are named by number and do not disturb the
// others; --vehicle evaluates another file's values.
#include <gtest/gtest.h>
#include <cstdlib>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_command.h"
#include "oracle/newton_euler.h"

namespace fs = std::filesystem;
using nlohmann::json;
using remora::test::quoted;
using remora::test::read_file;
using remora::test::remora_cmd;
using remora::test::run_command;
using remora::test::ScratchDir;
using remora::test::write_file;

namespace {

const fs::path kSource = REMORA_SOURCE_DIR;
constexpr double kTolerance = 1e-9;  // generated vs oracle, relative (both exact to ~1e-15)

std::vector<json> lines_of(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& a) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = a.at(static_cast<std::size_t>(i)).get<double>();
  return v;
}

double max_rel(const json& rows, const Eigen::MatrixXd& expected) {
  double worst = 0;
  for (int i = 0; i < expected.rows(); ++i)
    for (int j = 0; j < expected.cols(); ++j) {
      const double got =
          expected.cols() == 1 && rows.at(0).is_number()
              ? rows.at(static_cast<std::size_t>(i)).get<double>()
              : rows.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(j)).get<double>();
      worst = std::max(worst, std::abs(got - expected(i, j)) / (1.0 + expected.norm()));
    }
  return worst;
}

TEST(DynamicsCli, EvaluatesEachLineAndNamesMalformedOnes) {
  ScratchDir dir("dynamics");
  const fs::path input = dir.path() / "in.jsonl";
  write_file(
      input,
      R"({"q":[1,2,3,0.1,-0.4,2.0],"qdot":[0.3,-0.2,0.1,0.05,0.2,-0.3],"tau":[1,-2,0.5,3,1,-1],"vc":[0.4,-0.3,0.1]})"
      "\n"
      R"({"q":[1,2,3],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0]})"
      "\n"
      "this is not json\n"
      R"({"q":[0,0,0,0,0,0],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0]})"
      "\n");
  const auto r = run_command(remora_cmd("dynamics"), dir.path(), input.string());
  EXPECT_EQ(r.status, 1) << "a malformed line makes the exit status non-zero";
  const auto out = lines_of(r.out);
  ASSERT_EQ(out.size(), 4u) << r.out;
  EXPECT_EQ(out[1].at("line"), 2);
  EXPECT_NE(out[1].at("error").get<std::string>().find("'q'"), std::string::npos);
  EXPECT_EQ(out[2].at("line"), 3);
  EXPECT_NE(r.err.find("line 2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 3:"), std::string::npos) << r.err;

  const auto vehicle = remora::oracle::micro_auv_table1();
  for (std::size_t k : {std::size_t{0}, std::size_t{3}}) {
    const json& o = out[k];
    ASSERT_TRUE(o.contains("M")) << o.dump();
    const auto q = vec<6>(o.at("q"));
    const auto qdot = vec<6>(o.at("qdot"));
    const auto vc = vec<3>(o.at("vc"));
    const Eigen::VectorXd tau = vec<6>(o.at("tau"));
    const auto g = remora::oracle::generalized_dynamics(vehicle, q, qdot, vc);
    EXPECT_LT(max_rel(o.at("M"), g.M), kTolerance);
    EXPECT_LT(max_rel(o.at("H"), g.H), kTolerance);
    EXPECT_LT(max_rel(o.at("S"), g.S), kTolerance);
    EXPECT_LT(max_rel(o.at("qddot"), remora::oracle::forward_dynamics(vehicle, q, qdot, vc, tau)),
              kTolerance);
  }
  EXPECT_EQ(vec<3>(out[3].at("vc")), Eigen::Vector3d::Zero()) << "vc defaults to zero";
}

TEST(DynamicsCli, VehicleFileValuesReplaceTheBuiltInOnes) {
  ScratchDir dir("dynamics-vehicle");
  std::string text = read_file(kSource / "generator/vehicles/micro_auv.yaml");
  const std::string from = "mass: {value: 2.5,";
  text.replace(text.find(from), from.size(), "mass: {value: 5.0,");
  write_file(dir.path() / "heavy.yaml", text);
  const fs::path input = dir.path() / "in.jsonl";
  write_file(input, R"({"q":[0,0,0,0.2,0.1,0.3],"qdot":[0.5,0,0,0,0,0],"tau":[1,1,1,1,1,1]})"
                    "\n");
  const auto r =
      run_command(remora_cmd("dynamics --vehicle '" + (dir.path() / "heavy.yaml").string() + "'"),
                  dir.path(), input.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = lines_of(r.out);
  auto vehicle = remora::oracle::micro_auv_table1();
  vehicle.m = 5.0;
  const auto g = remora::oracle::generalized_dynamics(
      vehicle, vec<6>(out[0].at("q")), vec<6>(out[0].at("qdot")), Eigen::Vector3d::Zero());
  EXPECT_LT(max_rel(out[0].at("M"), g.M), kTolerance);
  EXPECT_LT(max_rel(out[0].at("H"), g.H), kTolerance);
}

TEST(DynamicsCli, VehicleFileOfAnotherStructureIsRefused) {
  ScratchDir dir("dynamics-structure");
  const auto r =
      run_command(remora_cmd("dynamics --vehicle '" +
                             (kSource / "tests/vehicles/tilted_auv.yaml").string() + "'"),
                  dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("tilted_auv.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thrusters"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------------
// remora dynamics

const std::string kGoodLine = R"({"q":[0,0,0,0,0,0],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0]})";

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

TEST(DynamicsBadInput, InvalidUtf8LineIsAnErrorLineAndTheNextLineIsAnswered) {
  ScratchDir dir("dyn-utf8");
  write_file(dir.path() / "in.jsonl",
             std::string(R"({"q":[0,0,0,0,0,0],"qdot":[0,0,0,0,0,0],"tau":[0,0,0,0,0,0],"x":")") +
                 "\xff" + "\"}\n" + kGoodLine + "\n");
  const auto r =
      run_command(remora_cmd("dynamics"), dir.path(), (dir.path() / "in.jsonl").string());
  EXPECT_EQ(r.status, 1) << r.err;
  const auto out = json_lines(r.out);  // every line is valid JSON (UTF-8)
  ASSERT_EQ(out.size(), 2u) << r.out;
  EXPECT_EQ(out[0].at("line"), 1);
  EXPECT_TRUE(out[0].at("error").is_string());
  EXPECT_TRUE(out[1].contains("qddot")) << out[1].dump();
  EXPECT_NE(r.err.find("line 1:"), std::string::npos) << r.err;
}

TEST(DynamicsBadInput, NonFiniteResultIsAnErrorLineNotAnAnswer) {
  ScratchDir dir("dyn-finite");
  write_file(dir.path() / "in.jsonl",
             R"({"q":[0,0,0,0,0,0],"qdot":[1e200,0,0,0,0,0],"tau":[0,0,0,0,0,0]})"
             "\n" +
                 kGoodLine + "\n");
  const auto r =
      run_command(remora_cmd("dynamics"), dir.path(), (dir.path() / "in.jsonl").string());
  EXPECT_EQ(r.status, 1);
  const auto out = json_lines(r.out);
  ASSERT_EQ(out.size(), 2u) << r.out;
  EXPECT_EQ(out[0].at("line"), 1);
  EXPECT_NE(out[0].at("error").get<std::string>().find("not finite"), std::string::npos);
  EXPECT_FALSE(out[0].contains("H"));
  EXPECT_TRUE(out[1].contains("H"));
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
}

TEST(DynamicsBadInput, OutputThatCannotBeWrittenExitsNonZeroWithAMessage) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  ScratchDir dir("dyn-full");
  write_file(dir.path() / "in.jsonl", kGoodLine + "\n");
  const int raw = std::system((remora_cmd("dynamics") + " < " + quoted(dir.path() / "in.jsonl") +
                               " > /dev/full 2> " + quoted(dir.path() / "err.txt"))
                                  .c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) != 0);
  EXPECT_NE(read_file(dir.path() / "err.txt").find("cannot write the output"), std::string::npos)
      << read_file(dir.path() / "err.txt");
}

}  // namespace
