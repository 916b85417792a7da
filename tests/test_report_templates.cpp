// The report's Mustache templates (templates/report/, embedded at build time): each parses and
// renders, a missing or broken template is an error that names it, and hand-made data gives
// the expected text (values as they are: the report is Markdown, nothing HTML-escaped).
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "remora/app/report_templates.h"

namespace mu = kainjow::mustache;

namespace {

// The message of the std::runtime_error that `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ReportTemplates, EveryOneOfTheReportsSectionsIsEmbedded) {
  const std::vector<std::string> names = remora::report_template_names();
  for (const char* name : {"summary", "table3", "observations", "campaign", "predictor",
                           "repaired_law", "explanations", "runs"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

TEST(ReportTemplates, EachParsesAndRendersWithNoTagLeft) {
  for (const std::string& name : remora::report_template_names()) {
    const mu::mustache tmpl(remora::report_template_text(name));
    EXPECT_TRUE(tmpl.is_valid()) << name << ": " << tmpl.error_message();
    const std::string out = remora::render_report_template(name, mu::data{});
    EXPECT_FALSE(out.empty()) << name;
    EXPECT_EQ(out.find("{{"), std::string::npos) << name;
    EXPECT_EQ(out.find("}}"), std::string::npos) << name;
  }
}

TEST(ReportTemplates, AMissingTemplateIsAnErrorNamingIt) {
  const std::string what =
      error_of([] { remora::render_report_template("no_such_section", mu::data{}); });
  EXPECT_NE(what.find("no_such_section.mustache"), std::string::npos) << what;
}

TEST(ReportTemplates, ABrokenTemplateIsAnErrorNamingIt) {
  const std::string what = error_of(
      [] { remora::render_template_text("broken", "| {{#rows}}{{cell}} |\n", mu::data{}); });
  EXPECT_NE(what.find("broken.mustache"), std::string::npos) << what;
  EXPECT_NE(what.find("Unclosed section \"rows\""), std::string::npos) << what;
}

TEST(ReportTemplates, TheRunsTableOfHandMadeRowsWithNothingEscaped) {
  const auto run = [](const char* scenario, const char* outcome) {
    return mu::data(mu::object{{"scenario", scenario},
                               {"reading", "no draw"},
                               {"controller", "ASMC"},
                               {"outcome", outcome},
                               {"position_error", "0.01"},
                               {"effort", "5.6e+08"},
                               {"sigma", "4e+06"},
                               {"kurtosis", "3.01"}});
  };
  const mu::data data = mu::object{
      {"runs", remora::template_list({run("S1a", "completed"),
                                      run("S<3>", "diverged at t = 2 s (\"yaw\" & roll)")})}};
  EXPECT_EQ(remora::render_report_template("runs", data),
            "\n## Every run at the scenario files' seeds\n\n"
            "| scenario | reading | controller | outcome | final position error [m] | ∫‖τ‖ dt | "
            "∫‖σ‖ dt | kurtosis ‖τ‖ |\n"
            "|---|---|---|---|---|---|---|---|\n"
            "| S1a | no draw | ASMC | completed | 0.01 | 5.6e+08 | 4e+06 | 3.01 |\n"
            "| S<3> | no draw | ASMC | diverged at t = 2 s (\"yaw\" & roll) | 0.01 | 5.6e+08 | "
            "4e+06 | 3.01 |\n");
}

TEST(ReportTemplates, TheObservationsHaveAColumnPerReading) {
  const mu::data data =
      mu::object{{"readings", remora::template_strings({"uniform (s = +1)", "per_parameter"})},
                 {"S1a", remora::template_strings({"a1", "a2"})},
                 {"S1b", remora::template_strings({"b1", "b2"})},
                 {"S2", remora::template_strings({"c1", "c2"})}};
  const std::string out = remora::render_report_template("observations", data);
  EXPECT_NE(out.find("| scenario | the paper | uniform (s = +1) | per_parameter |\n"
                     "|---|---|---|---|\n| S1a | "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(" | a1 | a2 |\n| S1b | "), std::string::npos) << out;
  const std::string last = " | c1 | c2 |\n";
  EXPECT_EQ(out.substr(out.size() - last.size()), last) << out;
}

TEST(ReportTemplates, TheTable3ClaimsSayWhyTheyAreNotComputable) {
  const mu::data outcomes = remora::template_list(
      {mu::object{{"controller", "ASMC"}, {"outcome", "completed"}},
       mu::object{{"controller", "SMC"}, {"outcome", "diverged at t = 3 s (yaw)"}}});
  const mu::data claims = remora::template_list(
      {mu::object{{"reading", "uniform (s = +1)"},
                  {"computable", true},
                  {"effort_spread", "4.2"},
                  {"sigma_holds", true},
                  {"kurtosis_holds", false},
                  {"outcomes", outcomes}},
       mu::object{{"reading", "per_parameter"}, {"computable", false}, {"outcomes", outcomes}}});
  const std::string out = remora::render_report_template("table3", mu::object{{"claims", claims}});
  const std::string tail =
      "The paper's claims on these numbers:\n\n"
      "- uniform (s = +1): about equal control effort — spread of ∫‖τ‖ dt 4.2 %; ASMC has the "
      "smallest ∫‖σ‖ dt — holds; ASMC has the smallest kurtosis of ‖τ‖ — does NOT hold.\n"
      "- per_parameter: not computable: ASMC completed; SMC diverged at t = 3 s (yaw);\n";
  ASSERT_GE(out.size(), tail.size());
  EXPECT_EQ(out.substr(out.size() - tail.size()), tail) << out;
}

}  // namespace
