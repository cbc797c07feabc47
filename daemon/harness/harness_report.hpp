#pragma once
// The harness's outputs: the JSON contract and a table for people.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/harness/harness_run.hpp"

namespace gravitas::daemon::harness {

/// {"scenarios": [...], "summary": {...}}; see docs/HARNESS.md for every field.
[[nodiscard]] nlohmann::json report_json(const std::vector<ScenarioOutcome>& outcomes);

[[nodiscard]] std::string report_table(const std::vector<ScenarioOutcome>& outcomes);

}  // namespace gravitas::daemon::harness
