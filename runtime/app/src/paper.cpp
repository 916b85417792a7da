#include "remora/app/paper.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace remora {

namespace {

constexpr std::array<const char*, 4> kScenarios = {"S1a", "S1b", "S2", "S3"};
constexpr const std::array<ControllerKind, 3>& kControllers = kControllerKinds;

}  // namespace

const std::array<Table3Indicator, 3> kPaperTable3 = {{
    {"∫‖τ‖ dt [N s]", [](const IndicatorSummary& x) { return x.tau_norm_integral; },
     {5.67e8, 5.58e8, 5.4e8}},
    {"∫‖σ‖ dt", [](const IndicatorSummary& x) { return x.sigma_norm_integral; },
     {4.0e6, 4.83e6, 16.7e6}},
    {"kurtosis of ‖τ‖", [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_pearson; },
     {3.01, 10.87, 5.03}},
}};

const PaperRun& PaperResults::get(const std::string& scenario, ControllerKind controller) const {
  for (const PaperRun& r : runs)
    if (r.scenario.name == scenario && r.scenario.controller == controller) return r;
  throw std::out_of_range("no run " + scenario + "/" + to_string(controller));
}

PaperResults run_paper(const std::string& dir, const std::string& out_dir,
                       const std::function<void(const std::string&, double)>& progress,
                       int seeds) {
  PaperResults results;
  results.seeds = seeds;
  std::vector<Scenario> bases;
  for (const char* name : kScenarios) {
    bases.push_back(read_scenario_file(dir + "/" + name + ".yaml"));
    for (ControllerKind kind : kControllers) {
      Scenario s = bases.back();
      s.controller = kind;
      const std::string label = fmt::format("{} {}", s.name, to_string(kind));
      RunOptions options;
      options.out_dir = out_dir;
      if (progress) options.progress = [&](double f) { progress(label, f); };
      RunResult r = run_scenario(s, options);
      results.runs.push_back({std::move(s), std::move(r)});
    }
  }
  for (const Scenario& base : bases) {
    if (!base.uncertainty.enabled && !base.current.enabled) continue;  // S1a: no draw to vary
    for (int seed = 1; seed <= seeds; ++seed) {
      for (ControllerKind kind : kControllers) {
        Scenario s = base;
        s.controller = kind;
        s.set_seed(static_cast<std::uint64_t>(seed));
        const std::string label = fmt::format("{} {} seed {}", s.name, to_string(kind), seed);
        RunOptions options;
        if (progress) options.progress = [&](double f) { progress(label, f); };
        RunResult r = run_scenario(s, options);
        double n_rr = 1.0;
        for (const ParameterDraw& d : r.draw)
          if (d.name == "N_rr") n_rr = d.factor;
        results.sweep.push_back({s.name, kind, s.seed, std::move(r), n_rr});
      }
    }
  }
  return results;
}

std::string seed_study_csv(const PaperResults& results) {
  std::string csv =
      "scenario,controller,seed,N_rr_factor,completed,end_time,final_position_error,"
      "tau_norm_integral,sigma_norm_integral,tau_norm_kurtosis_pearson\n";
  for (const SeedRun& r : results.sweep) {
    const IndicatorSummary& i = r.result.indicators;
    csv += fmt::format("{},{},{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", r.scenario,
                       to_string(r.controller), r.seed, r.N_rr_factor, r.result.completed ? 1 : 0,
                       r.result.end_time, r.result.final_position_error, i.tau_norm_integral,
                       i.sigma_norm_integral, i.tau_norm_kurtosis_pearson);
  }
  return csv;
}

Table3Claims check_table3(const std::array<const IndicatorSummary*, 3>& ind) {
  std::array<double, 3> effort{}, sigma{}, kurtosis{};
  for (std::size_t i = 0; i < 3; ++i) {
    effort[i] = ind[i]->tau_norm_integral;
    sigma[i] = ind[i]->sigma_norm_integral;
    kurtosis[i] = ind[i]->tau_norm_kurtosis_pearson;
  }
  const auto [lo, hi] = std::minmax_element(effort.begin(), effort.end());
  return {true, sigma[0] < sigma[1] && sigma[0] < sigma[2],
          kurtosis[0] < kurtosis[1] && kurtosis[0] < kurtosis[2], (*hi - *lo) / *lo};
}

Table3Claims check_table3(const PaperResults& results) {
  std::array<const IndicatorSummary*, 3> ind{};
  bool completed = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const RunResult& r = results.get("S3", kControllers[i]).result;
    ind[i] = &r.indicators;
    completed = completed && r.completed;
  }
  Table3Claims claims = check_table3(ind);
  claims.computable = completed;
  return claims;
}

namespace {

// "completed", or where and why the run stopped, short enough for a table cell.
std::string outcome(const RunResult& r) {
  if (r.completed) return "completed";
  const auto colon = r.failure.find(':');
  const auto semicolon = r.failure.find(';');
  std::string cause = r.failure.substr(colon == std::string::npos ? 0 : colon + 2,
                                       semicolon == std::string::npos ? std::string::npos
                                                                      : semicolon - colon - 2);
  return fmt::format("diverged at t = {:.3g} s ({})", r.end_time, cause);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Indicator {
  const char* label;
  double (*get)(const IndicatorSummary&);
  const std::array<double, 3>* paper;
};

const std::array<Indicator, 8> kIndicators = {{
    {"∫‖τ‖ dt [N s]", [](const IndicatorSummary& x) { return x.tau_norm_integral; }, &kPaperTable3[0].paper},
    {"∫‖σ‖ dt", [](const IndicatorSummary& x) { return x.sigma_norm_integral; }, &kPaperTable3[1].paper},
    {"kurtosis of ‖τ‖ (plain, normal = 3)",
     [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_pearson; }, &kPaperTable3[2].paper},
    {"excess kurtosis of ‖τ‖", [](const IndicatorSummary& x) { return x.tau_norm_kurtosis_excess; },
     nullptr},
    {"∫‖τ‖² dt [N² s]", [](const IndicatorSummary& x) { return x.tau_norm_squared_integral; },
     nullptr},
    {"RMS ‖σ‖", [](const IndicatorSummary& x) { return x.sigma_norm_rms; }, nullptr},
    {"total variation of τ [N/s]",
     [](const IndicatorSummary& x) { return x.tau_total_variation_rate; }, nullptr},
    {"max cross-track error [m]", [](const IndicatorSummary& x) { return x.max_cross_track_error; },
     nullptr},
}};

std::string table3(const std::array<double, 3>* values_by_indicator_unused,
                   const std::array<std::array<double, 3>, kIndicators.size()>& values) {
  static_cast<void>(values_by_indicator_unused);
  std::string out =
      "| indicator | ASMC | SMC | CTC-PD | paper ASMC | paper SMC | paper CTC-PD |\n"
      "|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < kIndicators.size(); ++k) {
    out += fmt::format("| {} ", kIndicators[k].label);
    for (double v : values[k]) out += fmt::format("| {:.4g} ", v);
    for (std::size_t i = 0; i < 3; ++i)
      out += kIndicators[k].paper ? fmt::format("| {:.3g} ", (*kIndicators[k].paper)[i])
                                  : std::string("| – ");
    out += "|\n";
  }
  return out;
}

std::string claims_text(const Table3Claims& c) {
  return fmt::format(
      "about equal control effort — spread of ∫‖τ‖ dt {:.1f} %; ASMC has the smallest ∫‖σ‖ dt — "
      "{}; ASMC has the smallest kurtosis of ‖τ‖ — {}",
      100 * c.effort_spread, c.asmc_smallest_sigma_integral ? "holds" : "does NOT hold",
      c.asmc_smallest_kurtosis ? "holds" : "does NOT hold");
}

}  // namespace

std::string paper_report(const PaperResults& results) {
  std::string out;
  const PaperRun& s3a = results.get("S3", ControllerKind::asmc);
  out += fmt::format(
      "## Table 3 — S3 path following at the scenario files' seed ({})\n\n"
      "The paper's absolute values are not reproducible from its text (units unstated, spec §7); "
      "its claim is the ordering.\n\n",
      s3a.scenario.seed);
  const Table3Claims claims = check_table3(results);
  if (claims.computable) {
    std::array<std::array<double, 3>, kIndicators.size()> values{};
    for (std::size_t k = 0; k < kIndicators.size(); ++k)
      for (std::size_t i = 0; i < 3; ++i)
        values[k][i] = kIndicators[k].get(results.get("S3", kControllers[i]).result.indicators);
    out += table3(nullptr, values);
    out += "\nThe paper's claims on these numbers: " + claims_text(claims) + ".\n";
  } else {
    out += "Not computable at this seed:";
    for (ControllerKind k : kControllers)
      out += fmt::format(" {} {};", display_name(k), outcome(results.get("S3", k).result));
    out += "\n";
  }

  out += "\n## Section 5 observations (ASMC, at the scenario files' seeds)\n\n"
         "| scenario | the paper | measured |\n|---|---|---|\n";
  const RunResult& s1a = results.get("S1a", ControllerKind::asmc).result;
  const RunResult& s1b = results.get("S1b", ControllerKind::asmc).result;
  const RunResult& s2 = results.get("S2", ControllerKind::asmc).result;
  const double K_min = results.get("S1a", ControllerKind::asmc).scenario.gains_asmc.K_min;
  out += fmt::format(
      "| S1a | K_11 rises from K_min to ≈ 4.7 within t ∈ [0, 0.6] s, then decays to K_min | "
      "peak K_11 = {:.3g} at t = {:.3g} s; K_11(10 s) = {:.3g} (K_min = {}); u(10 s) = {:.4f} "
      "m/s |\n",
      s1a.K11_peak, s1a.K11_peak_time, s1a.final_K(0), K_min, s1a.final_qdot(0));
  if (s1b.completed)
    out += fmt::format(
        "| S1b | gains settle at non-zero values that cancel the current; xy deviation from S1a "
        "≈ 0.2 m | K(10 s) = [{:.3g}]; xy deviation from S1a = {:.3g} m |\n",
        fmt::join(s1b.final_K.data(), s1b.final_K.data() + 6, ", "),
        (s1b.final_q.head<2>() - s1a.final_q.head<2>()).norm());
  else
    out += "| S1b | gains settle at non-zero values that cancel the current; xy deviation from "
           "S1a ≈ 0.2 m | " + outcome(s1b) + " |\n";
  if (s2.completed)
    out += fmt::format(
        "| S2 | steady state again by t ≈ 5 s; final position error ≈ 1e-2 m in each direction "
        "| max |σ_i| below 10 μ after t = {:.3g} s; final position error [{:.2g}, {:.2g}, "
        "{:.2g}] m (norm {:.3g} m) |\n",
        s2.sigma_settle_time, s2.final_error(0), s2.final_error(1), s2.final_error(2),
        s2.final_position_error);
  else
    out += "| S2 | steady state again by t ≈ 5 s; final position error ≈ 1e-2 m in each "
           "direction | " + outcome(s2) + " |\n";

  out += "\n## Every run at the scenario files' seeds\n\n"
         "| scenario | controller | outcome | final position error [m] | ∫‖τ‖ dt | ∫‖σ‖ dt | "
         "kurtosis ‖τ‖ |\n|---|---|---|---|---|---|---|\n";
  for (const PaperRun& r : results.runs)
    out += fmt::format("| {} | {} | {} | {:.3g} | {:.4g} | {:.4g} | {:.4g} |\n", r.scenario.name,
                       display_name(r.scenario.controller), outcome(r.result),
                       r.result.final_position_error, r.result.indicators.tau_norm_integral,
                       r.result.indicators.sigma_norm_integral,
                       r.result.indicators.tau_norm_kurtosis_pearson);

  if (results.seeds <= 0) return out;

  out += fmt::format(
      "\n## Seed study: seeds 1–{} (each seed: another current and another ±15 % draw)\n\n"
      "| scenario | controller | completed | diverged with N_rr −15 % | diverged with N_rr +15 % "
      "| median final position error [m] | median ∫‖τ‖ dt | median ∫‖σ‖ dt |\n"
      "|---|---|---|---|---|---|---|---|\n",
      results.seeds);
  for (const char* name : {"S1b", "S2", "S3"})
    for (ControllerKind k : kControllers) {
      int done = 0, low = 0, low_div = 0, high = 0, high_div = 0;
      std::vector<double> err, effort, sig;
      for (const SeedRun& r : results.sweep) {
        if (r.scenario != name || r.controller != k) continue;
        const bool is_low = r.N_rr_factor < 1.0;
        (is_low ? low : high) += 1;
        if (r.result.completed) {
          ++done;
          err.push_back(r.result.final_position_error);
          effort.push_back(r.result.indicators.tau_norm_integral);
          sig.push_back(r.result.indicators.sigma_norm_integral);
        } else {
          (is_low ? low_div : high_div) += 1;
        }
      }
      out += fmt::format("| {} | {} | {}/{} | {}/{} | {}/{} | {:.3g} | {:.4g} | {:.4g} |\n", name,
                         display_name(k), done, low + high, low_div, low, high_div, high,
                         median(err), median(effort), median(sig));
    }

  // Table 3 over the seeds where all three controllers completed S3 (paired comparison).
  std::vector<std::uint64_t> paired;
  for (int seed = 1; seed <= results.seeds; ++seed) {
    int ok = 0;
    for (const SeedRun& r : results.sweep)
      if (r.scenario == "S3" && r.seed == static_cast<std::uint64_t>(seed) && r.result.completed)
        ++ok;
    if (ok == 3) paired.push_back(static_cast<std::uint64_t>(seed));
  }
  out += fmt::format("\n### Table 3 over the {} seeds where all three controllers completed S3 "
                     "(medians; paired seeds)\n\n",
                     paired.size());
  if (paired.empty()) return out + "No seed qualifies.\n";
  std::array<std::array<double, 3>, kIndicators.size()> medians{};
  int asmc_sigma_wins = 0, asmc_kurtosis_wins = 0;
  for (std::size_t k = 0; k < kIndicators.size(); ++k)
    for (std::size_t i = 0; i < 3; ++i) {
      std::vector<double> v;
      for (const SeedRun& r : results.sweep)
        if (r.scenario == "S3" && r.controller == kControllers[i] &&
            std::find(paired.begin(), paired.end(), r.seed) != paired.end())
          v.push_back(kIndicators[k].get(r.result.indicators));
      medians[k][i] = median(v);
    }
  for (std::uint64_t seed : paired) {
    std::array<const IndicatorSummary*, 3> ind{};
    for (const SeedRun& r : results.sweep)
      if (r.scenario == "S3" && r.seed == seed)
        ind[static_cast<std::size_t>(r.controller)] = &r.result.indicators;
    const Table3Claims c = check_table3(ind);
    asmc_sigma_wins += c.asmc_smallest_sigma_integral;
    asmc_kurtosis_wins += c.asmc_smallest_kurtosis;
  }
  out += table3(nullptr, medians);
  out += fmt::format(
      "\nPer seed: ASMC has the smallest ∫‖σ‖ dt in {}/{} seeds and the smallest kurtosis of "
      "‖τ‖ in {}/{} seeds.\n",
      asmc_sigma_wins, paired.size(), asmc_kurtosis_wins, paired.size());
  return out;
}

}  // namespace remora
