#include "daemon/dds/health_view.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "daemon/dds/conversions.hpp"
#include "daemon/dds/health_msg.hpp"
#include "daemon/dds/progress_view.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "daemon/time/unix_time.hpp"

namespace gravitas::daemon::dds {

namespace {

using Key = std::pair<std::string, int>;

nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const gravitas::msg::JointHealth& joint) {
  nlohmann::json estimates = nlohmann::json::array();
  for (const auto& e : joint.estimates()) {
    estimates.push_back({{"name", e.name()},
                         {"value", number(e.value())},
                         {"ci95", {number(e.ci95_low()), number(e.ci95_high())}}});
  }
  nlohmann::json trend = nlohmann::json::array();
  for (const auto& t : joint.trend()) {
    trend.push_back({{"parameter", t.parameter()},
                     {"slope_per_cycle", number(t.slope_per_cycle())},
                     {"sigma_per_cycle", number(t.sigma_per_cycle())},
                     {"cycles_to_limit", number(t.cycles_to_limit())}});
  }
  nlohmann::json hypotheses = nlohmann::json::array();
  for (const auto& h : joint.hypotheses()) {
    hypotheses.push_back({{"kind", h.kind()},
                          {"joint", h.joint()},
                          {"confidence", number(h.confidence())},
                          {"evidence", h.evidence()}});
  }
  return {{"device_id", joint.device_id()},
          {"joint", joint.joint()},
          {"level", std::string(level_name(joint.level()))},
          {"message", joint.message()},
          {"model", joint.model()},
          {"cycle", joint.cycle()},
          {"stamp_ns", joint.stamp_ns()},
          {"calibration_status", joint.calibration_status()},
          {"estimates", estimates},
          {"trend", trend},
          {"hypotheses", hypotheses}};
}

std::string estimate_text(const gravitas::msg::JointHealth& joint, const std::string& name) {
  for (const auto& e : joint.estimates()) {
    if (e.name() == name) {
      char buffer[96];
      if (std::isfinite(e.ci95_low()) && std::isfinite(e.ci95_high())) {
        std::snprintf(buffer, sizeof buffer, "%.4f [%.4f, %.4f]", e.value(), e.ci95_low(),
                      e.ci95_high());
      } else {
        std::snprintf(buffer, sizeof buffer, "%.4f", e.value());
      }
      return buffer;
    }
  }
  return "-";
}

const gravitas::msg::Estimate* find_estimate(const gravitas::msg::JointHealth& joint,
                                             const std::string& name) {
  for (const auto& e : joint.estimates()) {
    if (e.name() == name) return &e;
  }
  return nullptr;
}

// RFC 4180: quoted when it holds a comma, quote or line break.
std::string csv_quoted(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    quoted += c;
    if (c == '"') quoted += '"';
  }
  return quoted + "\"";
}

std::string csv_value(double value) {
  if (!std::isfinite(value)) return {};
  char buffer[64];  // the shortest text that reads back as the same double, as the other csv
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return {buffer, result.ptr};
}

// Without a formatter (callers other than the CLI): Unix seconds, as `--since @S` reads them.
std::string default_time(double unix_s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "@%.0f", std::floor(unix_s));
  return buffer;
}

gravitas::msg::JointHealth as_stale(gravitas::msg::JointHealth joint) {
  joint.level(3);
  joint.message("daemon not alive (liveliness lost); last verdict: " + joint.message());
  return joint;
}

struct Counts {
  std::size_t devices = 0;
  std::size_t joints = 0;
  std::array<std::size_t, 4> levels{};
};

Counts count(const std::vector<gravitas::msg::JointHealth>& health) {
  Counts counts;
  std::set<std::string> devices;
  for (const auto& joint : health) {
    devices.insert(joint.device_id());
    ++counts.joints;
    ++counts.levels[std::min<std::size_t>(joint.level(), 3)];
  }
  counts.devices = devices.size();
  return counts;
}

// The rows to print, in order: filtered by level (the device filter applies when sampling).
std::vector<gravitas::msg::JointHealth> rows(const std::map<Key, gravitas::msg::JointHealth>& state,
                                             const HealthViewOptions& options) {
  std::vector<gravitas::msg::JointHealth> all;
  for (const auto& [key, joint] : state) {
    if (joint.level() >= static_cast<std::uint8_t>(options.min_level)) {
      all.push_back(joint);
    }
  }
  if (options.sort == HealthSort::kLevel) {
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& a, const auto& b) { return a.level() > b.level(); });
  }
  return all;
}

}  // namespace

diagnostics::Level parse_level(const std::string& name) {
  std::string upper;
  for (const char c : name) {
    upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  if (const auto level = diagnostics::level_from_string(upper)) {
    return *level;
  }
  throw std::invalid_argument("level '" + name + "' is none of OK, WARN, ERROR, STALE");
}

HealthFormat parse_health_format(const std::string& name) {
  if (name == "table") return HealthFormat::kTable;
  if (name == "csv") return HealthFormat::kCsv;
  if (name == "json") return HealthFormat::kJson;
  if (name == "jsonl") return HealthFormat::kJsonl;
  throw std::invalid_argument("format '" + name + "' is none of table, csv, json, jsonl");
}

bool device_matches(const std::string& device_id, const std::vector<std::string>& patterns) {
  if (patterns.empty()) {
    return true;
  }
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& pattern) {
    if (!pattern.empty() && pattern.back() == '*') {
      return device_id.rfind(pattern.substr(0, pattern.size() - 1), 0) == 0;
    }
    return device_id == pattern;
  });
}

std::string health_summary(const std::vector<gravitas::msg::JointHealth>& health) {
  const auto counts = count(health);
  return std::to_string(counts.devices) + " device(s), " + std::to_string(counts.joints) +
         " joint(s): " + std::to_string(counts.levels[0]) + " OK, " +
         std::to_string(counts.levels[1]) + " WARN, " + std::to_string(counts.levels[2]) +
         " ERROR, " + std::to_string(counts.levels[3]) + " STALE";
}

std::string health_json(const gravitas::msg::JointHealth& joint) { return to_json(joint).dump(); }

std::string health_csv_header() {
  return "device_id,joint,level,cycle,stamp_ns,calibration_status,gain_deg_per_v,"
         "gain_ci95_low_deg_per_v,gain_ci95_high_deg_per_v,offset_deg,offset_ci95_low_deg,"
         "offset_ci95_high_deg,message\n";
}

std::string health_csv_row(const gravitas::msg::JointHealth& joint) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict) on long "literal" + string chains.
  std::string row = csv_quoted(joint.device_id());
  for (const std::string& field :
       {std::to_string(joint.joint()), std::string(level_name(joint.level())),
        std::to_string(joint.cycle()), std::to_string(joint.stamp_ns()),
        csv_quoted(joint.calibration_status())}) {
    row.append(",").append(field);
  }
  for (const char* name : {"gain_deg_per_v", "offset_deg"}) {
    const auto* e = find_estimate(joint, name);
    for (const double value :
         {e ? e->value() : NAN, e ? e->ci95_low() : NAN, e ? e->ci95_high() : NAN}) {
      row.append(",").append(csv_value(value));
    }
  }
  return row.append(",").append(csv_quoted(joint.message())).append("\n");
}

std::string health_table(const std::vector<gravitas::msg::JointHealth>& health) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %5s %-5s %6s %-14s %-32s %-32s %s\n", "DEVICE", "JOINT",
                "LEVEL", "CYCLE", "CALIBRATION", "GAIN deg/V [95% CI]", "OFFSET deg [95% CI]",
                "MESSAGE");
  out << line;
  for (const auto& joint : health) {
    std::snprintf(
        line, sizeof line, "%-16s %5u %-5s %6llu %-14s %-32s %-32s %s\n", joint.device_id().c_str(),
        static_cast<unsigned>(joint.joint()), std::string(level_name(joint.level())).c_str(),
        static_cast<unsigned long long>(joint.cycle()), joint.calibration_status().c_str(),
        estimate_text(joint, "gain_deg_per_v").c_str(), estimate_text(joint, "offset_deg").c_str(),
        joint.message().c_str());
    out << line;
  }
  return out.str();
}

int run_health_view(const HealthViewOptions& options, std::ostream& out, std::ostream& err,
                    const std::atomic<bool>& stop) {
  Participant participant(options.domain_id, options.network, "gravitas-health");
  SampleReader<gravitas::msg::JointHealth> reader(participant, Channel::kHealth);
  std::map<Key, gravitas::msg::JointHealth> state;
  const bool json = options.format == HealthFormat::kJson;

  if (!options.follow) {
    // TRANSIENT_LOCAL hands a new reader every instance's latest sample right after discovery,
    // in one burst: collect until a short quiet spell, or at most 2 s after the first sample
    // (a daemon with a short interval never falls quiet).
    const auto deadline = std::chrono::steady_clock::now() + options.discovery_timeout;
    auto stop_at = std::chrono::steady_clock::time_point::max();
    auto quiet_until = std::chrono::steady_clock::time_point::max();
    bool any = false;  // any health at all, whether the device filter keeps it or not
    while (!stop.load()) {
      const auto now = std::chrono::steady_clock::now();
      if ((now >= deadline && !any) || now >= quiet_until || now >= stop_at) {
        break;
      }
      bool received = false;
      for (auto& joint : reader.wait_and_take(std::chrono::milliseconds(50))) {
        received = any = true;
        if (device_matches(joint.device_id(), options.devices)) {
          state[{joint.device_id(), joint.joint()}] = joint;
        }
      }
      // Each daemon's burst follows its discovery: a newly matched one extends the collection.
      const bool matched = reader.events().matched_changed;
      if (any && (received || matched)) {
        if (stop_at == std::chrono::steady_clock::time_point::max() || matched) {
          stop_at = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        }
        quiet_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
      }
    }
    if (any && state.empty()) {
      err << "gravitas health: no device matches --device (health of other devices received)\n";
      return 1;
    }
    if (state.empty()) {
      err << "gravitas health: no health received on DDS domain " << options.domain_id << " within "
          << options.discovery_timeout.count()
          << " ms: is gravitasd running with the same --domain and network settings?\n";
      return 1;
    }
    std::vector<gravitas::msg::JointHealth> everything;
    for (const auto& [key, joint] : state) {
      everything.push_back(joint);
    }
    const auto shown = rows(state, options);
    switch (options.format) {
      case HealthFormat::kJson:
      case HealthFormat::kJsonl: {
        const bool array = options.format == HealthFormat::kJson;
        out << (array ? "[" : "");
        for (std::size_t i = 0; i < shown.size(); ++i) {
          out << (array ? (i == 0 ? "\n" : ",\n") : "") << health_json(shown[i])
              << (array ? "" : "\n");
        }
        out << (array ? (shown.empty() ? "]\n" : "\n]\n") : "");
        break;
      }
      case HealthFormat::kCsv:
        out << health_csv_header();
        for (const auto& joint : shown) out << health_csv_row(joint);
        break;
      case HealthFormat::kTable:
        // The summary line belongs to the table: machine formats hold only the joints.
        out << health_table(shown) << health_summary(everything) << " (" << shown.size()
            << " shown)\n";
        break;
    }
    return 0;
  }

  bool header_printed = false;
  const auto format_time = options.format_time ? options.format_time : default_time;
  // Every follow line carries the wall-clock time the change was seen.
  const auto print = [&](const gravitas::msg::JointHealth& joint) {
    const std::string seen = format_time(time::now_unix_s());
    if (json || options.format == HealthFormat::kJsonl) {
      auto object = to_json(joint);
      object["seen_at"] = seen;
      out << object.dump() << "\n";
    } else if (options.format == HealthFormat::kCsv) {
      out << (header_printed ? "" : "seen_at," + health_csv_header()) << csv_quoted(seen) << ","
          << health_csv_row(joint);
      header_printed = true;
    } else {
      const std::string table = health_table({joint});
      const std::string header = table.substr(0, table.find('\n') + 1);
      const std::string line = table.substr(header.size());
      // The header once, then one line per change.
      if (!header_printed)
        out << std::string(seen.size(), ' ').replace(0, 4, "TIME") << ' ' << header;
      out << seen << ' ' << line;
      header_printed = true;
    }
    out.flush();
  };
  std::set<Key> stale;  // shown as STALE since the daemon was lost, until it publishes again
  // A running cycle's phases between the verdicts, in the table only (the JSON stream stays one
  // health object per line) and not with a level filter (phases have no level).
  std::optional<SampleReader<gravitas::msg::Progress>> progress;
  if (options.format == HealthFormat::kTable && options.min_level == diagnostics::Level::kOk) {
    progress.emplace(participant, Channel::kProgress);
  }
  ProgressChanges changes;
  while (!stop.load()) {
    for (auto& sample : progress ? progress->take() : std::vector<gravitas::msg::Progress>{}) {
      if (device_matches(sample.device_id(), options.devices) && changes.changed(sample)) {
        const std::string seen = format_time(time::now_unix_s());
        if (!header_printed) {
          const std::string table = health_table({});
          out << std::string(seen.size(), ' ').replace(0, 4, "TIME") << ' '
              << table.substr(0, table.find('\n') + 1);
          header_printed = true;
        }
        out << seen << ' ' << progress_line(sample) << "\n";
        out.flush();
      }
    }
    for (auto& joint : reader.wait_and_take(std::chrono::milliseconds(200))) {
      if (!device_matches(joint.device_id(), options.devices)) {
        continue;
      }
      state[{joint.device_id(), joint.joint()}] = joint;
      stale.erase({joint.device_id(), joint.joint()});
      if (joint.level() >= static_cast<std::uint8_t>(options.min_level)) {
        print(joint);
      }
    }
    const auto events = reader.events();
    if (SampleReader<gravitas::msg::JointHealth>::writers_lost(events)) {
      // Once per joint: a second lost event (liveliness, then the unmatch) changes nothing.
      for (const auto& [key, joint] : state) {
        if (stale.insert(key).second) {
          print(as_stale(joint));  // STALE is at or above every level filter
        }
      }
    }
  }
  return 0;
}

}  // namespace gravitas::daemon::dds
