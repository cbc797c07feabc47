#include "daemon/service/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include "daemon/dds/security.hpp"
#include "daemon/time/duration.hpp"
#include "plant/bounded_file.hpp"

namespace gravitas::daemon::service {

namespace {

constexpr double kMaxAgeDays = 36525.0;

[[noreturn]] void fail(std::string_view source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(std::string(source) + ": " + key + ": " + what);
}

void check_keys(const toml::table& table, std::string_view source, const std::string& where,
                const std::set<std::string>& allowed) {
  for (const auto& [key, value] : table) {
    if (allowed.count(std::string(key.str())) == 0) {
      std::string list;
      for (const auto& name : allowed) {
        list += (list.empty() ? "" : ", ") + name;
      }
      fail(source, where.empty() ? std::string(key.str()) : where + "." + std::string(key.str()),
           "unknown key (known here: " + list + ")");
    }
  }
}

const toml::table* subtable(const toml::table& root, std::string_view source,
                            const std::string& name) {
  const auto* node = root.get(name);
  if (node == nullptr) {
    return nullptr;
  }
  if (!node->is_table()) {
    fail(source, name, "must be a table ([" + name + "])");
  }
  return node->as_table();
}

template <typename T>
void read_value(const toml::table* table, std::string_view source, const std::string& prefix,
                const std::string& key, T& out, const char* type_name) {
  if (table == nullptr) {
    return;
  }
  const auto* node = table->get(key);
  if (node == nullptr) {
    return;
  }
  // The type is checked before the value is read: toml++ converts a float to an integer
  // without a range check (domain = 2e32 was undefined behaviour, found by fuzz_config).
  if constexpr (std::is_same_v<T, double>) {
    if (!node->is_number()) {
      fail(source, prefix + key, std::string("must be a ") + type_name);
    }
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    if (!node->is_integer()) {
      fail(source, prefix + key, std::string("must be a ") + type_name);
    }
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!node->is_boolean()) {
      fail(source, prefix + key, std::string("must be a ") + type_name);
    }
  } else {
    if (!node->is_string()) {
      fail(source, prefix + key, std::string("must be a ") + type_name);
    }
  }
  out = *node->value<T>();
}

std::chrono::milliseconds read_duration(const toml::table* table, std::string_view source,
                                        const std::string& prefix, const std::string& key,
                                        std::chrono::milliseconds fallback) {
  std::string text;
  read_value(table, source, prefix, key, text, "duration string such as \"30s\"");
  if (text.empty()) {
    return fallback;
  }
  try {
    return time::parse_duration(text);
  } catch (const std::invalid_argument& e) {
    fail(source, prefix + key, e.what());
  }
}

std::vector<std::string> read_strings(const toml::table* table, std::string_view source,
                                      const std::string& prefix, const std::string& key) {
  std::vector<std::string> out;
  if (table == nullptr || table->get(key) == nullptr) {
    return out;
  }
  const auto* array = table->get(key)->as_array();
  if (array == nullptr) {
    fail(source, prefix + key, "must be an array of strings");
  }
  for (const auto& element : *array) {
    if (!element.is_string()) {
      fail(source, prefix + key, "must be an array of strings");
    }
    out.push_back(*element.value<std::string>());
  }
  return out;
}

std::uint64_t to_unsigned(std::int64_t value, std::string_view source, const std::string& key) {
  if (value < 0) {
    fail(source, key, "must not be negative (got " + std::to_string(value) + ")");
  }
  return static_cast<std::uint64_t>(value);
}

}  // namespace

DaemonConfig parse_config(std::string_view toml_text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream what;
    what << source << ":" << e.source().begin.line << ":" << e.source().begin.column
         << ": TOML syntax error: " << e.description();
    throw std::invalid_argument(what.str());
  }
  check_keys(
      root, source, "",
      {"daemon", "schedule", "device", "thresholds", "storage", "dds", "commands", "synthetic"});

  DaemonConfig config;
  config.source = std::string(source);

  const auto* daemon = subtable(root, source, "daemon");
  if (daemon != nullptr) {
    check_keys(*daemon, source, "daemon",
               {"runner", "test_mode", "cycles", "workers", "pace", "pace_priority",
                "pace_max_miss_fraction"});
  }
  std::string runner(to_string(config.runner));
  read_value(daemon, source, "daemon.", "runner", runner, "string");
  config.runner = parse_runner(runner, source);
  read_value(daemon, source, "daemon.", "test_mode", config.test_mode, "boolean");
  std::int64_t cycles = 0;
  read_value(daemon, source, "daemon.", "cycles", cycles, "integer");
  config.cycles = to_unsigned(cycles, source, "daemon.cycles");
  std::int64_t workers = 0;
  read_value(daemon, source, "daemon.", "workers", workers, "integer");
  if (workers < 0 || workers > 1024) {
    fail(source, "daemon.workers", "must be 0..1024 (0: one per core)");
  }
  config.workers = static_cast<unsigned>(workers);
  std::string pace(pace::to_string(config.pace.mode));
  read_value(daemon, source, "daemon.", "pace", pace, "string");
  config.pace.mode = parse_pace(pace, source, "daemon.pace");
  std::int64_t priority = config.pace.priority;
  read_value(daemon, source, "daemon.", "pace_priority", priority, "integer");
  if (priority < 1 || priority > 99) {
    fail(source, "daemon.pace_priority", "must be a SCHED_FIFO priority, 1..99");
  }
  config.pace.priority = static_cast<int>(priority);
  read_value(daemon, source, "daemon.", "pace_max_miss_fraction", config.pace.max_miss_fraction,
             "number");
  if (!(config.pace.max_miss_fraction >= 0.0 && config.pace.max_miss_fraction <= 1.0)) {
    fail(source, "daemon.pace_max_miss_fraction", "must be a fraction of the deadlines, 0..1");
  }

  const auto* schedule = subtable(root, source, "schedule");
  if (schedule != nullptr) {
    check_keys(*schedule, source, "schedule",
               {"interval", "calibration_interval", "check_interval", "window", "jitter",
                "cycle_timeout"});
    if (schedule->contains("interval") && schedule->contains("calibration_interval")) {
      fail(source, "schedule.calibration_interval",
           "is schedule.interval under its other name; give one of them");
    }
  }
  config.interval = read_duration(schedule, source, "schedule.", "interval", config.interval);
  config.interval =
      read_duration(schedule, source, "schedule.", "calibration_interval", config.interval);
  config.check_interval =
      read_duration(schedule, source, "schedule.", "check_interval", config.check_interval);
  if (schedule != nullptr && schedule->contains("window")) {
    std::string window;
    read_value(schedule, source, "schedule.", "window", window, "string");
    try {
      config.window = parse_window(window);
    } catch (const std::invalid_argument& e) {
      fail(source, "schedule.window", e.what());
    }
  }
  read_value(schedule, source, "schedule.", "jitter", config.jitter, "number");
  if (!(config.jitter >= 0.0 && config.jitter <= 0.5)) {
    fail(source, "schedule.jitter", "must be a fraction of the interval, 0..0.5");
  }
  config.cycle_timeout =
      read_duration(schedule, source, "schedule.", "cycle_timeout", config.cycle_timeout);

  if (const auto* devices = root.get("device"); devices != nullptr) {
    const auto* array = devices->as_array();
    if (array == nullptr) {
      fail(source, "device", "must be an array of tables ([[device]])");
    }
    std::size_t index = 0;
    for (const auto& element : *array) {
      const std::string prefix = "device[" + std::to_string(index) + "].";
      const auto* table = element.as_table();
      if (table == nullptr) {
        fail(source, "device[" + std::to_string(index) + "]", "must be a table");
      }
      check_keys(
          *table, source, "device[" + std::to_string(index) + "]",
          {"id", "model", "seed", "method", "pace", "driver", "driver_config", "description"});
      DeviceConfig device;
      read_value(table, source, prefix, "id", device.id, "string");
      read_value(table, source, prefix, "model", device.model, "string");
      read_value(table, source, prefix, "driver", device.driver, "string");
      read_value(table, source, prefix, "driver_config", device.driver_config, "string");
      read_value(table, source, prefix, "description", device.description, "string");
      if (device.driver.empty() && (!device.driver_config.empty() || !device.description.empty())) {
        fail(source, prefix + (device.driver_config.empty() ? "description" : "driver_config"),
             "needs driver (the plugin it is for)");
      }
      std::int64_t seed = 1;
      read_value(table, source, prefix, "seed", seed, "integer");
      device.seed = to_unsigned(seed, source, prefix + "seed");
      std::string method(estimator::to_string(device.method));
      read_value(table, source, prefix, "method", method, "string");
      if (device.id.empty()) {
        fail(source, prefix + "id", "is missing or empty (give each device a unique id)");
      }
      if (device.model.empty()) {
        fail(source, prefix + "model", "is missing or empty (e.g. \"two-link\")");
      }
      const auto parsed_method = estimator::method_from_string(method);
      if (!parsed_method) {
        fail(source, "device " + device.id + ".method",
             "must be \"default\" or \"paper\", not \"" + method + "\"");
      }
      device.method = *parsed_method;
      if (table->contains("pace")) {
        std::string device_pace;
        read_value(table, source, prefix, "pace", device_pace, "string");
        device.pace = parse_pace(device_pace, source, "device " + device.id + ".pace");
      }
      config.devices.push_back(device);
      ++index;
    }
  }

  const auto* thresholds = subtable(root, source, "thresholds");
  if (thresholds != nullptr) {
    check_keys(*thresholds, source, "thresholds",
               {"max_current_fraction_warn", "gain_ci95_halfwidth_warn_percent",
                "offset_ci95_halfwidth_warn_deg", "stale_after_intervals"});
  }
  auto& t = config.thresholds;
  read_value(thresholds, source, "thresholds.", "max_current_fraction_warn",
             t.cycle.max_current_fraction_warn, "number");
  read_value(thresholds, source, "thresholds.", "gain_ci95_halfwidth_warn_percent",
             t.cycle.gain_ci95_halfwidth_warn_percent, "number");
  read_value(thresholds, source, "thresholds.", "offset_ci95_halfwidth_warn_deg",
             t.cycle.offset_ci95_halfwidth_warn_deg, "number");
  std::int64_t stale = t.stale_after_intervals;
  read_value(thresholds, source, "thresholds.", "stale_after_intervals", stale, "integer");
  if (stale < 1 || stale > 1000) {
    fail(source, "thresholds.stale_after_intervals", "must be 1..1000");
  }
  t.stale_after_intervals = static_cast<int>(stale);
  // A threshold no cycle can reach (inf, 1e300) is no threshold: each has a range that means
  // something for its quantity.
  struct Range {
    const char* key;
    double value;
    double max;
    const char* unit;
  };
  for (const auto& [key, value, max, unit] :
       {Range{"max_current_fraction_warn", t.cycle.max_current_fraction_warn, 1.0,
              "a fraction of the current limit"},
        Range{"gain_ci95_halfwidth_warn_percent", t.cycle.gain_ci95_halfwidth_warn_percent, 100.0,
              "percent of the gain"},
        Range{"offset_ci95_halfwidth_warn_deg", t.cycle.offset_ci95_halfwidth_warn_deg, 90.0,
              "degrees"}}) {
    if (!(value > 0.0 && value <= max)) {
      std::ostringstream range;
      range << "must be a number in (0, " << max << "] (" << unit << "), not " << value;
      fail(source, std::string("thresholds.") + key, range.str());
    }
  }

  const auto* storage = subtable(root, source, "storage");
  if (storage != nullptr) {
    check_keys(*storage, source, "storage",
               {"path", "retention_interval", "trace_max_age_days", "verdict_max_age_days",
                "cycle_max_age_days"});
  }
  read_value(storage, source, "storage.", "path", config.storage_path, "string");
  auto& retention = config.retention;
  retention.interval =
      read_duration(storage, source, "storage.", "retention_interval", retention.interval);
  for (const auto& [key, days] :
       {std::pair<const char*, double*>{"trace_max_age_days", &retention.trace_max_age_days},
        {"verdict_max_age_days", &retention.verdict_max_age_days},
        {"cycle_max_age_days", &retention.cycle_max_age_days}}) {
    read_value(storage, source, "storage.", key, *days, "number");
    if (!std::isfinite(*days) || *days < 0.0 || *days > kMaxAgeDays) {
      fail(source, std::string("storage.") + key,
           "must be a number of days in [0, 36525] (0: keep; at most 100 years)");
    }
  }

  const auto* dds = subtable(root, source, "dds");
  if (dds != nullptr) {
    check_keys(*dds, source, "dds",
               {"domain", "localhost_only", "interfaces", "peers", "liveliness_lease",
                "diagnostics_period", "discovery_servers", "security"});
  }
  std::int64_t domain = 0;
  config.domain_given = dds != nullptr && dds->get("domain") != nullptr;
  read_value(dds, source, "dds.", "domain", domain, "integer");
  if (domain < 0 || domain > 232) {
    fail(source, "dds.domain", "must be 0..232 (got " + std::to_string(domain) + ")");
  }
  config.domain_id = static_cast<int>(domain);
  read_value(dds, source, "dds.", "localhost_only", config.network.localhost_only, "boolean");
  config.network.interfaces = read_strings(dds, source, "dds.", "interfaces");
  config.network.peers = read_strings(dds, source, "dds.", "peers");
  config.liveliness_lease =
      read_duration(dds, source, "dds.", "liveliness_lease", config.liveliness_lease);
  // Readers (gravitas health, the harness) request 3 s; a longer offer would not match them.
  if (config.liveliness_lease < std::chrono::milliseconds(300) ||
      config.liveliness_lease > std::chrono::milliseconds(3000)) {
    fail(source, "dds.liveliness_lease", "must be 300ms..3s");
  }
  config.diagnostics_period =
      read_duration(dds, source, "dds.", "diagnostics_period", config.diagnostics_period);
  config.network.discovery_servers = read_strings(dds, source, "dds.", "discovery_servers");
  if (const auto* node = dds == nullptr ? nullptr : dds->get("security"); node != nullptr) {
    if (!node->is_table()) {
      fail(source, "dds.security", "must be a table ([dds.security])");
    }
    const auto* security = node->as_table();
    check_keys(*security, source, "dds.security",
               {"identity_ca", "certificate", "private_key", "permissions_ca", "governance",
                "permissions"});
    dds::SecuritySettings files;
    for (const auto& [key, target] :
         {std::pair<const char*, std::string*>{"identity_ca", &files.identity_ca},
          {"certificate", &files.certificate},
          {"private_key", &files.private_key},
          {"permissions_ca", &files.permissions_ca},
          {"governance", &files.governance},
          {"permissions", &files.permissions}}) {
      read_value(security, source, "dds.security.", key, *target, "string (an absolute path)");
    }
    dds::check_security_files(files, std::string(source) + ": dds.security.");
    config.network.security = std::move(files);
  }

  const auto* commands = subtable(root, source, "commands");
  if (commands != nullptr) {
    check_keys(*commands, source, "commands", {"token"});
  }
  read_value(commands, source, "commands.", "token", config.command_token, "string");

  const auto* synthetic = subtable(root, source, "synthetic");
  if (synthetic != nullptr) {
    check_keys(*synthetic, source, "synthetic", {"cycle_time"});
  }
  config.synthetic_cycle_time =
      read_duration(synthetic, source, "synthetic.", "cycle_time", config.synthetic_cycle_time);
  return config;
}

DaemonConfig load_config_file(const std::string& path, const std::string& hint) {
  const std::string text = plant::read_bounded_file(path, "config file", hint);
  return parse_config(text, path);
}

std::string default_config_path() { return GRAVITAS_DEFAULT_CONFIG_PATH; }

std::string config_file_to_read(const std::string& config_flag,
                                const std::filesystem::path& default_path) {
  if (!config_flag.empty()) {
    return config_flag;
  }
  std::error_code error;
  const auto status = std::filesystem::symlink_status(default_path, error);
  // Absent (or a path through a non-directory): the embedded default. Any other trouble, such as
  // a directory that may not be searched, is reported by reading the file.
  if (status.type() == std::filesystem::file_type::not_found ||
      error == std::errc::no_such_file_or_directory || error == std::errc::not_a_directory) {
    return {};
  }
  return default_path.string();
}

DeviceConfig parse_device_flag(std::string_view text, std::size_t index) {
  DeviceConfig device;
  std::string_view rest = text;
  if (const auto eq = rest.find('='); eq != std::string_view::npos) {
    device.id = std::string(rest.substr(0, eq));
    rest = rest.substr(eq + 1);
  }
  if (const auto colon = rest.rfind(':'); colon != std::string_view::npos) {
    const std::string seed(rest.substr(colon + 1));
    if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos ||
        seed.size() > 19) {
      throw std::invalid_argument("--device '" + std::string(text) + "': seed '" + seed +
                                  "' is not a non-negative integer (form: ID=MODEL:SEED)");
    }
    device.seed = std::stoull(seed);
    rest = rest.substr(0, colon);
  } else {
    device.seed = index + 1;
  }
  device.model = std::string(rest);
  if (device.model.empty()) {
    throw std::invalid_argument("--device '" + std::string(text) +
                                "': the model is empty (forms: MODEL, ID=MODEL, ID=MODEL:SEED)");
  }
  if (device.id.empty()) {
    device.id = "hand-" + std::to_string(index + 1);
  }
  return device;
}

std::string_view to_string(RunnerKind runner) {
  return runner == RunnerKind::kSynthetic ? "synthetic" : "estimator";
}

RunnerKind parse_runner(std::string_view text, std::string_view source) {
  for (const RunnerKind runner : {RunnerKind::kEstimator, RunnerKind::kSynthetic}) {
    if (text == to_string(runner)) {
      return runner;
    }
  }
  fail(source, "daemon.runner",
       "must be \"estimator\" or \"synthetic\", not \"" + std::string(text) + "\"");
}

pace::PaceMode parse_pace(std::string_view text, std::string_view source, std::string_view key) {
  const auto mode = pace::pace_mode_from_string(text);
  if (!mode) {
    fail(source, std::string(key),
         "must be \"none\" or \"realtime\", not \"" + std::string(text) + "\"");
  }
  return *mode;
}

pace::PaceSettings pace_for(const DaemonConfig& config, const DeviceConfig& device) {
  pace::PaceSettings settings = config.pace;
  settings.mode = device.pace.value_or(config.pace.mode);
  return settings;
}

void validate(const DaemonConfig& config) {
  const std::string& source = config.source;
  if (config.devices.empty()) {
    fail(source, "device", "no device configured (add a [[device]] table or --device)");
  }
  // After the flags: --interval may have moved the calibration interval.
  if (config.check_interval.count() > 0 &&
      (config.interval.count() == 0 || config.check_interval >= config.interval)) {
    fail(source, "schedule.check_interval",
         "must be shorter than the calibration interval (schedule.interval, " +
             time::format_duration(config.interval) +
             "), which a check fills; set it below, or to \"0\" for no checks");
  }
  std::set<std::string> ids;
  for (const auto& device : config.devices) {
    if (!ids.insert(device.id).second) {
      fail(source, "device", "id '" + device.id + "' is used twice (ids must be unique)");
    }
  }
}

}  // namespace gravitas::daemon::service
