#include "daemon/harness/harness_report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

namespace gravitas::daemon::harness {
namespace {

using nlohmann::json;

double median(std::vector<int> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string kind_name(const ScenarioFault& f) { return std::string(plant::to_string(f.kind)); }

/// The isolated kind's name, or `none` when nothing was isolated.
std::string isolated_name(const FaultOutcome& f, const char* none) {
  return f.isolated_kind ? std::string(plant::to_string(*f.isolated_kind)) : none;
}

/// Acceptance: at or above the minimum, a step is detected within 2 cycles of onset and a ramp
/// within 3 cycles of crossing the minimum. Precondition: f.minimum_cycle is set.
bool within_acceptance(const FaultOutcome& f) {
  const int allowed = f.fault.profile == plant::FaultProfile::kStep ? 2 : 3;
  return f.detected && f.detected_cycle <= *f.minimum_cycle + allowed;
}

json fault_json(const FaultOutcome& f) {
  json j{{"joint", f.fault.joint},
         {"kind", kind_name(f.fault)},
         {"onset_cycle", f.fault.onset_cycle},
         {"profile", f.fault.profile == plant::FaultProfile::kStep ? "step" : "ramp"},
         {"magnitude", f.fault.magnitude},
         {"detected", f.detected},
         {"detected_cycle", nullptr},
         {"delay_cycles", nullptr},
         {"isolated_kind", nullptr},
         {"isolated_joint", nullptr},
         {"level", std::string(diagnostics::to_string(f.level))}};
  if (f.fault.profile == plant::FaultProfile::kRamp) j["ramp_cycles"] = f.fault.ramp_cycles;
  const std::optional<double> minimum = documented_minimum(f.fault.kind);
  j["minimum_magnitude"] = minimum ? json(*minimum) : json(nullptr);
  j["minimum_cycle"] = f.minimum_cycle ? json(*f.minimum_cycle) : json(nullptr);
  j["within_acceptance"] = f.minimum_cycle ? json(within_acceptance(f)) : json(nullptr);
  if (f.detected) {
    j["detected_cycle"] = f.detected_cycle;
    j["delay_cycles"] = f.delay_cycles;
    j["self_test_cause"] = std::string(estimator::to_string(f.self_test_cause));
    if (f.isolated_kind) {
      j["isolated_kind"] = std::string(plant::to_string(*f.isolated_kind));
      j["isolated_joint"] = f.isolated_joint;
      j["isolated_confidence"] = f.isolated_confidence;
    }
  }
  return j;
}

/// Faults present from a unit's first or second cycle: no healthy cycle, or one, to compare with.
/// What can be known then is in docs/DIAGNOSTICS.md; they are summarised apart.
constexpr int kEarlyOnsetCycles = 2;

bool early_onset(const FaultOutcome& f) { return f.fault.onset_cycle < kEarlyOnsetCycles; }

struct Summary {
  int faults = 0, detected = 0, kind_correct = 0, joint_correct = 0;
  int at_or_above_minimum = 0, within_acceptance = 0;
  struct Early {
    int faults = 0, detected = 0, kind_correct = 0;
  } early;
  int healthy_joint_cycles = 0, false_alarms = 0;
  std::map<std::string, std::vector<int>> delays;
  struct KindCounts {
    int faults = 0, detected = 0;
    int at_or_above_minimum = 0;  ///< faults that reached their documented minimum
    int within_acceptance = 0;    ///< ... and of those, the ones caught in time
  };
  std::map<std::string, KindCounts> by_kind;
  std::map<std::string, std::map<std::string, int>> confusion;
};

Summary summarise(const std::vector<ScenarioOutcome>& outcomes) {
  Summary s;
  for (const ScenarioOutcome& o : outcomes) {
    s.healthy_joint_cycles += o.healthy_joint_cycles;
    s.false_alarms += o.false_alarms;
    for (const FaultOutcome& f : o.faults) {
      if (early_onset(f)) {
        ++s.early.faults;
        if (f.detected) ++s.early.detected;
        if (f.detected && f.isolated_kind == f.fault.kind) ++s.early.kind_correct;
        continue;
      }
      ++s.faults;
      const std::string kind = kind_name(f.fault);
      Summary::KindCounts& counts = s.by_kind[kind];
      ++counts.faults;
      if (f.minimum_cycle) {
        ++counts.at_or_above_minimum;
        ++s.at_or_above_minimum;
        if (within_acceptance(f)) ++counts.within_acceptance, ++s.within_acceptance;
      }
      if (!f.detected) {
        ++s.confusion[kind]["undetected"];
        continue;
      }
      ++s.detected;
      ++counts.detected;
      s.delays[kind].push_back(f.delay_cycles);
      ++s.confusion[kind][isolated_name(f, "none")];
      if (f.isolated_kind == f.fault.kind) ++s.kind_correct;
      if (f.isolated_joint == f.fault.joint) ++s.joint_correct;
    }
  }
  return s;
}

double ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }

}  // namespace

json report_json(const std::vector<ScenarioOutcome>& outcomes) {
  json scenarios = json::array();
  for (const ScenarioOutcome& o : outcomes) {
    json faults = json::array();
    for (const FaultOutcome& f : o.faults) faults.push_back(fault_json(f));
    json alarms = json::array();
    for (const CycleLog& c : o.cycles) {
      for (const std::string& a : c.alarms) alarms.push_back({{"cycle", c.cycle}, {"alarm", a}});
    }
    scenarios.push_back({{"file", o.scenario.file},
                         {"device", o.scenario.device},
                         {"seed", o.scenario.seed},
                         {"cycles", o.scenario.cycles},
                         {"healthy_joint_cycles", o.healthy_joint_cycles},
                         {"false_alarms", o.false_alarms},
                         {"wall_time_s", o.wall_time_s},
                         {"faults", faults},
                         {"alarms", alarms}});
  }
  const Summary s = summarise(outcomes);
  json delay = json::object();
  for (const auto& [kind, v] : s.delays) {
    delay[kind] = {{"median", median(v)},
                   {"worst", *std::max_element(v.begin(), v.end())},
                   {"count", v.size()}};
  }
  json confusion = json::object();
  for (const auto& [kind, row] : s.confusion) confusion[kind] = row;
  json detection = json::object();
  for (const auto& [kind, c] : s.by_kind) {
    detection[kind] = {
        {"faults", c.faults},
        {"detected", c.detected},
        {"rate", ratio(c.detected, c.faults)},
        {"at_or_above_minimum", c.at_or_above_minimum},
        {"within_acceptance", c.within_acceptance},
        {"acceptance_rate", c.at_or_above_minimum > 0
                                ? json(ratio(c.within_acceptance, c.at_or_above_minimum))
                                : json(nullptr)}};
  }
  json summary{{"scenarios", outcomes.size()},
               {"faults", s.faults},
               {"detected", s.detected},
               {"detection_rate", ratio(s.detected, s.faults)},
               {"healthy_joint_cycles", s.healthy_joint_cycles},
               {"false_alarms", s.false_alarms},
               {"false_alarms_per_1000_healthy_joint_cycles",
                1000.0 * ratio(s.false_alarms, s.healthy_joint_cycles)},
               {"kind_isolation_rate", ratio(s.kind_correct, s.detected)},
               {"joint_isolation_rate", ratio(s.joint_correct, s.detected)},
               {"at_or_above_minimum", s.at_or_above_minimum},
               {"within_acceptance", s.within_acceptance},
               {"acceptance_rate", ratio(s.within_acceptance, s.at_or_above_minimum)},
               {"early_onset",
                {{"onset_before_cycle", kEarlyOnsetCycles},
                 {"faults", s.early.faults},
                 {"detected", s.early.detected},
                 {"detection_rate", ratio(s.early.detected, s.early.faults)},
                 {"kind_isolation_rate", ratio(s.early.kind_correct, s.early.detected)}}},
               {"detection_by_kind", detection},
               {"delay_cycles", delay},
               {"confusion", confusion}};
  return {{"scenarios", scenarios}, {"summary", summary}};
}

std::string report_table(const std::vector<ScenarioOutcome>& outcomes) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-44s %6s %7s %6s  %s\n", "scenario", "seed", "healthy",
                "false", "faults (kind@joint onset -> detected cycle, delay, isolated as)");
  out << line;
  for (const ScenarioOutcome& o : outcomes) {
    std::ostringstream faults;
    for (const FaultOutcome& f : o.faults) {
      faults << kind_name(f.fault) << "@" << f.fault.joint << " " << f.fault.onset_cycle;
      if (f.detected) {
        faults << " -> " << f.detected_cycle << " (+" << f.delay_cycles << ") as "
               << isolated_name(f, "?") << "@" << f.isolated_joint;
      } else {
        faults << " -> undetected";
      }
      faults << "; ";
    }
    std::snprintf(line, sizeof line, "%-44s %6llu %7d %6d  %s\n", o.scenario.file.c_str(),
                  static_cast<unsigned long long>(o.scenario.seed), o.healthy_joint_cycles,
                  o.false_alarms, faults.str().c_str());
    out << line;
  }
  const Summary s = summarise(outcomes);
  std::snprintf(line, sizeof line,
                "\ndetection %d/%d (%.1f %%), false alarms %d in %d healthy joint-cycles (%.2f per "
                "1000), kind isolated %.1f %%, joint isolated %.1f %%\n",
                s.detected, s.faults, 100.0 * ratio(s.detected, s.faults), s.false_alarms,
                s.healthy_joint_cycles, 1000.0 * ratio(s.false_alarms, s.healthy_joint_cycles),
                100.0 * ratio(s.kind_correct, s.detected),
                100.0 * ratio(s.joint_correct, s.detected));
  out << line;
  std::snprintf(line, sizeof line,
                "in time (at or above the minimum) %d/%d (%.1f %%); onset in cycle 0 or 1, "
                "reported apart: detected %d/%d\n",
                s.within_acceptance, s.at_or_above_minimum,
                100.0 * ratio(s.within_acceptance, s.at_or_above_minimum), s.early.detected,
                s.early.faults);
  out << line;
  out << "detected per kind (and, at or above the documented minimum, in time): ";
  for (const auto& [kind, c] : s.by_kind) {
    out << kind << " " << c.detected << "/" << c.faults;
    if (c.at_or_above_minimum > 0) {
      out << " (" << c.within_acceptance << "/" << c.at_or_above_minimum << ")";
    }
    out << "; ";
  }
  out << "\ndelay (cycles) per kind: ";
  for (const auto& [kind, v] : s.delays) {
    out << kind << " median " << median(v) << " worst " << *std::max_element(v.begin(), v.end())
        << "; ";
  }
  out << "\nconfusion (true kind: isolated kind x count):\n";
  for (const auto& [kind, row] : s.confusion) {
    out << "  " << kind << ":";
    for (const auto& [iso, count] : row) out << " " << iso << " x" << count;
    out << "\n";
  }
  return out.str();
}

}  // namespace gravitas::daemon::harness
