// The untrusted-input readers, each as one function of a byte string: the libFuzzer
// targets (fuzz_*.cpp, built with REMORA_FUZZ=ON) call them, and so does test_fuzz_inputs (every
// seed and every regression input, in the normal test suite, with any compiler).
//
// A documented rejection is a normal outcome: remora::InputFileError (VehicleFileError,
// ScenarioFileError) from the file readers, an error line from the dynamics reader,
// std::invalid_argument from the campaign folder's reader. Anything else
// escaping — another exception type, a crash, a sanitizer report, a hang — is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "micro_auv/model.hpp"
#include "remora/app/campaign.h"
#include "remora/app/dynamics_command.h"
#include "remora/app/scenario.h"
#include "remora/vehicle_file/vehicle_file.h"

namespace remora::fuzz {

/// A vehicle file's text: parse_vehicle, then the parameter table and the built-in model's
/// Params from it (what remora-gen and `--vehicle FILE` do with an accepted file). True when the
/// file is accepted, false for its documented rejection (VehicleFileError).
inline bool vehicle_file(const std::string& text) {
  try {
    const VehicleDescription vehicle = parse_vehicle(text, "fuzz.yaml");
    (void)parameter_table(vehicle);
    (void)params_from_vehicle<micro_auv::Model>(vehicle);
    return true;
  } catch (const InputFileError&) {
    return false;
  }
}

/// A scenario file's text: parse_scenario (the vehicle, a vehicle_file and failures are resolved
/// when a run starts, not here). True when the file is accepted, false for its documented
/// rejection (ScenarioFileError).
inline bool scenario_file(const std::string& text) {
  try {
    const Scenario scenario = parse_scenario(text, "fuzz.yaml");
    (void)scenario.gains();
    return true;
  } catch (const InputFileError&) {
    return false;
  }
}

/// `remora dynamics` on the built-in micro-AUV: every line gets exactly one reply, and every
/// reply is one valid JSON object. evaluate_json_lines handles bad lines itself: it must not
/// throw at all.
inline void dynamics_lines(const std::string& text) {
  const micro_auv::Model::Params params{};
  std::istringstream in(text);
  std::ostringstream out;
  std::ostringstream err;
  evaluate_json_lines(
      [&](const nlohmann::json& line) { return evaluate_dynamics<micro_auv::Model>(params, line); },
      in, out, err);
  std::istringstream lines(text);
  std::size_t expected = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++expected;
  std::istringstream replies(out.str());
  std::size_t received = 0;
  for (std::string reply; std::getline(replies, reply); ++received) {
    const nlohmann::json parsed = nlohmann::json::parse(reply);  // throws if not JSON: a finding
    if (!parsed.is_object()) throw std::logic_error("a dynamics reply is not a JSON object");
  }
  if (received != expected) throw std::logic_error("not one dynamics reply per input line");
}

/// A campaign folder's campaign.json, as --resume and campaign-merge read it, in a folder without
/// runs.csv (check_campaign_folder_text). True when accepted, false for its documented rejection.
inline bool campaign_json(const std::string& text) {
  try {
    (void)check_campaign_folder_text(text, "", "fuzz");
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

/// The campaign.json the runs_csv target's rows are read against: 3 runs of S1b in the uniform
/// reading (both signs), ASMC and PD, shard 1/1 (the seed corpus's runs.csv is its campaign's).
inline constexpr const char* kRunsCsvCampaign =
    R"({"controllers": ["asmc", "pd"], "mode": "uniform", "remora": "0.1.0", "runs": 3,
        "scenario": "S1b", "scenario_file": "S1b.yaml", "scenario_fnv1a64": "1adcb6b28baa964d",
        "schema": "remora-campaign/1", "seed": 7, "shard": "1/1", "signs": [1, -1]})";

/// A runs.csv (its header and rows), read against kRunsCsvCampaign as --resume reads the rows it
/// keeps, and summarised. True when every row is accepted, false for the documented rejection.
inline bool runs_csv(const std::string& text) {
  try {
    (void)check_campaign_folder_text(kRunsCsvCampaign, text, "fuzz");
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace remora::fuzz
