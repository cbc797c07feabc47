#include "daemon/harness/scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "plant/bounded_file.hpp"
#include "plant/fault_range.hpp"

namespace gravitas::daemon::harness {
namespace {

[[noreturn]] void fail(std::string_view source, std::string_view key, std::string_view what) {
  throw std::invalid_argument(std::string(source) + ": key '" + std::string(key) + "' " +
                              std::string(what));
}

void allow_only(const toml::table& t, std::string_view source, std::string_view prefix,
                std::initializer_list<std::string_view> keys) {
  for (const auto& [k, v] : t) {
    if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
      fail(source, std::string(prefix) + std::string(k.str()),
           "is not a known key (see docs/HARNESS.md)");
    }
  }
}

/// Reads t[key]; errors name the key as prefix + key.
std::int64_t integer(const toml::table& t, std::string_view source, std::string_view prefix,
                     std::string_view key, std::int64_t min, std::int64_t max) {
  const std::string name = std::string(prefix) + std::string(key);
  const toml::node* n = t.get(key);
  if (n == nullptr) fail(source, name, "is missing");
  const auto v = n->value_exact<std::int64_t>();
  if (!v) fail(source, name, "must be an integer");
  if (*v < min || *v > max) {
    fail(source, name, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return *v;
}

/// Reads the string t[key]; nullopt when absent, an error naming the key when not a string.
std::optional<std::string> optional_text(const toml::table& t, std::string_view source,
                                         const std::string& name, std::string_view key) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto v = n->value_exact<std::string>();
  if (!v) fail(source, name, "must be a string");
  return *v;
}

// The plant's own range for each kind (plant/fault_range.hpp), checked at load so a scenario
// that the plant would refuse mid-run is refused with its file and key instead.
void check_magnitude(plant::FaultKind kind, double m, std::string_view source,
                     const std::string& name) {
  if (!std::isfinite(m)) fail(source, name, "must be a finite number");
  if (const std::string error = plant::magnitude_error(kind, m); !error.empty()) {
    std::ostringstream msg;
    msg << "is " << m << ": for " << plant::to_string(kind) << ", " << error;
    fail(source, name, msg.str());
  }
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw std::invalid_argument(msg.str());
  }
  allow_only(root, source, "", {"device", "seed", "cycles", "fault", "description"});
  Scenario s;
  s.file = std::string(source);
  const auto device = optional_text(root, source, "device", "device");
  if (!device || device->empty()) fail(source, "device", "must name a device model or file");
  (void)optional_text(root, source, "description", "description");
  s.device = *device;
  s.seed = static_cast<std::uint64_t>(integer(root, source, "", "seed", 0, INT64_MAX));
  s.cycles = static_cast<int>(integer(root, source, "", "cycles", 1, 1000000));
  if (const toml::node* faults = root.get("fault")) {
    const toml::array* list = faults->as_array();
    if (list == nullptr) fail(source, "fault", "must be a list of [[fault]] tables");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const toml::table* t = (*list)[i].as_table();
      const std::string prefix = "fault[" + std::to_string(i + 1) + "].";
      if (t == nullptr) fail(source, prefix, "must be a table");
      allow_only(*t, source, prefix,
                 {"joint", "kind", "onset_cycle", "profile", "magnitude", "ramp_cycles"});
      const auto key = [&](const char* k) { return prefix + k; };
      ScenarioFault f;
      const auto kind_name = optional_text(*t, source, key("kind"), "kind");
      if (!kind_name) fail(source, key("kind"), "is missing");
      const auto kind = plant::fault_kind_from_string(*kind_name);
      if (!kind) {
        fail(source, key("kind"),
             "'" + *kind_name +
                 "' is not a fault kind (sensor_gain, sensor_offset, sensor_noise, sensor_stuck, "
                 "tendon_slack, tendon_stiffness, tendon_friction, tendon_break, motor_torque)");
      }
      f.kind = *kind;
      f.joint = static_cast<int>(integer(*t, source, prefix, "joint", 1, 6));
      f.onset_cycle = static_cast<int>(integer(*t, source, prefix, "onset_cycle", 0, s.cycles - 1));
      const std::string profile =
          optional_text(*t, source, key("profile"), "profile").value_or("step");
      if (profile == "step") {
        f.profile = plant::FaultProfile::kStep;
      } else if (profile == "ramp") {
        f.profile = plant::FaultProfile::kRamp;
        f.ramp_cycles = static_cast<int>(integer(*t, source, prefix, "ramp_cycles", 1, 1000000));
      } else {
        fail(source, key("profile"), "must be \"step\" or \"ramp\", not \"" + profile + "\"");
      }
      if (f.profile == plant::FaultProfile::kStep && t->contains("ramp_cycles")) {
        fail(source, key("ramp_cycles"), "only applies to profile = \"ramp\"");
      }
      if (plant::fault_takes_magnitude(f.kind)) {
        const toml::node* m = t->get("magnitude");
        if (m == nullptr) fail(source, key("magnitude"), "is missing");
        const auto v = m->value<double>();
        if (!v || !m->is_number()) fail(source, key("magnitude"), "must be a number");
        check_magnitude(f.kind, *v, source, key("magnitude"));
        f.magnitude = *v;
      } else if (t->contains("magnitude")) {
        fail(source, key("magnitude"), "is not taken by " + *kind_name);
      }
      s.faults.push_back(f);
    }
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(plant::read_bounded_file(path, "scenario file"), path);
}

std::optional<double> magnitude_at(const ScenarioFault& fault, int cycle) {
  if (cycle < fault.onset_cycle) return std::nullopt;
  const double fraction =
      fault.profile == plant::FaultProfile::kStep
          ? 1.0
          : std::min(1.0, static_cast<double>(cycle - fault.onset_cycle) / fault.ramp_cycles);
  // Noise is a multiple of the nominal noise: its healthy value is 1, not 0.
  if (fault.kind == plant::FaultKind::kSensorNoise) return 1.0 + (fault.magnitude - 1.0) * fraction;
  return fault.magnitude * fraction;
}

std::optional<double> documented_minimum(plant::FaultKind kind) {
  switch (kind) {
    case plant::FaultKind::kSensorGain:
      return 0.005;
    case plant::FaultKind::kSensorOffset:
      return 0.2;
    case plant::FaultKind::kSensorNoise:
      return 3.0;
    case plant::FaultKind::kTendonSlack:
      return 0.3;
    case plant::FaultKind::kTendonStiffness:
      // A softer tendon shows in the drive's response at the sweep corners and in the backlash
      // probe: at -50 % the largest standardised shift is 4.3 (joint 1) and 3.4 (joint 2), at
      // -60 % 11.7 and 27 (diagnostics/measured_two_link.cpp's command with --multiples 1.2).
      return 0.6;
    case plant::FaultKind::kTendonFriction:
      return 0.3;
    case plant::FaultKind::kMotorTorque:
      return 0.05;
    case plant::FaultKind::kSensorNonlinearity:
      return 0.01;
    case plant::FaultKind::kSensorStuck:
    case plant::FaultKind::kTendonBreak:
      return std::nullopt;
  }
  return std::nullopt;
}

double largest_plausible_magnitude(plant::FaultKind kind, double magnitude) {
  constexpr double kLargestFractionLost = 0.9;
  const bool fraction_lost =
      kind == plant::FaultKind::kTendonStiffness || kind == plant::FaultKind::kMotorTorque;
  return fraction_lost ? std::min(magnitude, kLargestFractionLost) : magnitude;
}

std::optional<int> minimum_reached_cycle(const ScenarioFault& fault, int cycles) {
  const std::optional<double> minimum = documented_minimum(fault.kind);
  for (int c = fault.onset_cycle; c < cycles; ++c) {
    const std::optional<double> m = magnitude_at(fault, c);
    // Magnitudes are compared by size: a gain or offset drift may be negative.
    if (m && (!minimum || std::abs(*m) >= *minimum - 1e-12)) return c;
  }
  return std::nullopt;
}

}  // namespace gravitas::daemon::harness
