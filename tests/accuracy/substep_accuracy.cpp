// The plant's substep rule against a tight reference (docs/closed-loop.md, "Substeps"): each
// scenario and seed runs three times through the runner, the same closed loop (controller at the
// scenario's step, thrust and current held over it) with three plants:
//   reference  RK4 at 1/64 of the step (at least 64 substeps, more where the damping needs them);
//   old        classical RK4 with n = ceil(h lambda_max / 1.0), |lambda h_sub| <= 1;
//   new        PlantSettings' default integrator and rule (or --integrator, --bound).
// The trajectory error of a rule is the max over the run of |p - p_ref| (position, m) and of
// max_i |angle_i - angle_i,ref| (attitude, rad), over the steps all three runs reached; a draw
// that diverges is compared up to its divergence (until the reference's angular rate first
// exceeds 1 rad/s, in a run the reference does not complete). Prints a Markdown table; exits 1 when the new
// rule's error exceeds the old rule's on any row, or when the reference, old and new runs do not
// end the same way (divergence detection must not move).
//
//   substep_accuracy [--scenarios DIR] [--quick] [--integrator rk4|exponential] [--bound B]
// (--quick: the rows ctest runs; --integrator, --bound: try another integrator or
// |lambda h_sub| bound as the new rule; 0, the default, is the integrator's default bound)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "remora/app/runner.h"
#include "remora/app/scenario.h"

namespace {

struct Trajectory {
  std::vector<remora::Vector6> q;  // after each step
  std::vector<double> rate;        // max_i |qdot_i| of the Euler angles after each step [rad/s]
  remora::RunResult result;
};

Trajectory run(const remora::Scenario& s, int min_substeps, remora::Integrator integrator,
               double bound) {
  Trajectory out;
  out.q.reserve(static_cast<std::size_t>(std::llround(s.duration / s.step)) + 1);
  remora::RunOptions options;
  options.adjust_plant = [&](remora::PlantSettings& p) {
    p.substeps = std::max(p.substeps, min_substeps);
    p.integrator = integrator;
    p.stiffness_bound = bound;
    if (min_substeps > 1) p.max_substeps = std::max(p.max_substeps, min_substeps * 1000);
  };
  options.observe_plant = [&](double, const remora::PlantState& x) {
    out.q.push_back(x.q);
    out.rate.push_back(x.qdot.tail<3>().cwiseAbs().maxCoeff());
  };
  out.result = remora::run_scenario(s, options);
  return out;
}

struct Error {
  double position = 0.0, attitude = 0.0;
};

Error error_of(const Trajectory& a, const Trajectory& ref, std::size_t steps) {
  Error e;
  for (std::size_t k = 0; k < steps; ++k) {
    e.position = std::max(e.position, (a.q[k].head<3>() - ref.q[k].head<3>()).norm());
    for (int i = 3; i < 6; ++i)
      e.attitude =
          std::max(e.attitude, std::abs(std::remainder(a.q[k](i) - ref.q[k](i), 2.0 * M_PI)));
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios";
  bool quick = false;
  remora::PlantSettings defaults;
  double new_bound = 0.0;  // the integrator's default
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--bound" && i + 1 < argc) {
      const char* text = argv[++i];
      char* end = nullptr;
      new_bound = std::strtod(text, &end);
      if (end == text || *end != '\0' || !(new_bound > 0.0)) {
        std::fprintf(stderr, "substep_accuracy: --bound must be a positive number, got '%s'\n",
                     text);
        return 2;
      }
    } else if (a == "--integrator" && i + 1 < argc) {
      const std::string name = argv[++i];
      if (name != "rk4" && name != "exponential") {
        std::fprintf(stderr, "substep_accuracy: --integrator must be rk4 or exponential\n");
        return 2;
      }
      defaults.integrator =
          name == "rk4" ? remora::Integrator::rk4 : remora::Integrator::exponential;
    } else if (a == "--scenarios" && i + 1 < argc) {
      dir = argv[++i];
    } else {
      std::fprintf(
          stderr,
          "usage: substep_accuracy [--scenarios DIR] [--quick] [--integrator rk4|exponential] "
          "[--bound B]\n");
      return 2;
    }
  }
  struct Case {
    const char* scenario;
    std::uint64_t seed;
  };
  std::vector<Case> cases;
  if (quick) {
    cases = {{"S1b", 1}, {"S1b", 2019}, {"S2", 1}, {"S3", 2}};
  } else {
    for (const char* name : {"S1b", "S2", "S3"})
      for (const std::uint64_t seed : {1, 2, 3, 4, 5, 2019}) cases.push_back({name, seed});
  }
  defaults.stiffness_bound = new_bound;
  std::printf(
      "new rule: %s, |lambda h_sub| <= %g; old rule: rk4, |lambda h_sub| <= 1; "
      "reference: rk4 at 1/64 of the step\n\n",
      remora::to_string(defaults.integrator), remora::effective_stiffness_bound(defaults));
  std::printf(
      "| scenario | seed | outcome | compared [s] | old error (m, rad) | new error (m, rad) "
      "| substeps per step old / new | forward_dynamics calls old / new |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  for (const Case& c : cases) {
    remora::Scenario s = remora::read_scenario_file(dir + "/" + c.scenario + ".yaml");
    s.set_seed(c.seed);
    const Trajectory ref = run(s, 64, remora::Integrator::rk4, 1.0);
    const Trajectory old_rule = run(s, 1, remora::Integrator::rk4, 1.0);
    const Trajectory new_rule = run(s, 1, defaults.integrator, new_bound);
    // Up to the divergence: the steps every run reached, and, when the reference diverges, only
    // before its angular rate first exceeds 1 rad/s (the finite-time runaway of a lowered yaw damping,
    // where a shift of the blow-up time alone makes any error large).
    std::size_t steps = std::min({ref.q.size(), old_rule.q.size(), new_rule.q.size()});
    for (std::size_t k = 0; k < steps && !ref.result.completed; ++k)
      if (ref.rate[k] > 1.0) {
        steps = k;
        break;
      }
    const Error e_old = error_of(old_rule, ref, steps);
    const Error e_new = error_of(new_rule, ref, steps);
    const auto per_step = [](const Trajectory& t) {
      return static_cast<double>(t.result.rk4_substeps) /
             static_cast<double>(std::max<std::size_t>(1, t.q.size()));
    };
    const bool same_outcome = ref.result.outcome == old_rule.result.outcome &&
                              ref.result.outcome == new_rule.result.outcome;
    const bool no_worse = e_new.position <= e_old.position && e_new.attitude <= e_old.attitude;
    if (!same_outcome || !no_worse) ++failures;
    std::printf(
        "| %s | %llu | %s%s | %.3f | %.2e, %.2e | %.2e, %.2e | %.3f / %.3f | %lld / %lld |%s\n",
        c.scenario, static_cast<unsigned long long>(c.seed), remora::to_string(ref.result.outcome),
        same_outcome ? "" : " (old or new ends otherwise)", static_cast<double>(steps) * s.step,
        e_old.position, e_old.attitude, e_new.position, e_new.attitude, per_step(old_rule),
        per_step(new_rule), 4LL * old_rule.result.rk4_substeps, 4LL * new_rule.result.rk4_substeps,
        no_worse ? "" : " **worse**");
    std::fflush(stdout);
  }
  if (failures)
    std::printf("\n%d row(s) fail: the new rule is worse or ends otherwise\n", failures);
  return failures ? 1 : 0;
}
