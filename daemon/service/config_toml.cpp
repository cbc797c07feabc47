#include <charconv>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "daemon/service/config.hpp"
#include "daemon/time/duration.hpp"

namespace gravitas::daemon::service {

namespace {

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(byte));
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The shortest text that reads back as the same double, always a TOML float.
std::string number(double value) {
  char text[64];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  std::string out(text, error == std::errc{} ? end : text);
  if (out.find_first_of(".eEn") == std::string::npos) {
    out += ".0";
  }
  return out;
}

std::string duration(std::chrono::milliseconds value) {
  return toml_quoted(time::format_duration(value));
}

std::string strings(const std::vector<std::string>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i == 0 ? "" : ", ") + toml_quoted(values[i]);
  }
  return out + "]";
}

const char* boolean(bool value) { return value ? "true" : "false"; }

}  // namespace

std::string to_toml(const DaemonConfig& config) {
  std::ostringstream out;
  out << "# gravitasd configuration in effect (file or embedded default, flags applied);\n"
         "# gravitasd --config reads it back.\n\n";
  out << "[daemon]\nrunner = " << toml_quoted(to_string(config.runner))
      << "\ntest_mode = " << boolean(config.test_mode) << "\ncycles = " << config.cycles
      << "\nworkers = " << config.workers
      << "\npace = " << toml_quoted(pace::to_string(config.pace.mode))
      << "\npace_priority = " << config.pace.priority
      << "\npace_max_miss_fraction = " << number(config.pace.max_miss_fraction) << "\n\n";
  out << "[schedule]\ninterval = " << duration(config.interval)
      << "\ncheck_interval = " << duration(config.check_interval)
      << "\njitter = " << number(config.jitter)
      << "\ncycle_timeout = " << duration(config.cycle_timeout) << "\n";
  if (config.window) {
    out << "window = " << toml_quoted(config.window->to_string()) << "\n";
  }
  out << "\n";
  for (const auto& device : config.devices) {
    out << "[[device]]\nid = " << toml_quoted(device.id)
        << "\nmodel = " << toml_quoted(device.model) << "\nseed = " << device.seed
        << "\nmethod = " << toml_quoted(estimator::to_string(device.method)) << "\n";
    if (device.pace) {
      out << "pace = " << toml_quoted(pace::to_string(*device.pace)) << "\n";
    }
    if (!device.driver.empty()) {
      out << "driver = " << toml_quoted(device.driver)
          << "\ndriver_config = " << toml_quoted(device.driver_config) << "\n";
    }
    if (!device.description.empty()) {
      out << "description = " << toml_quoted(device.description) << "\n";
    }
    out << "\n";
  }
  const auto& t = config.thresholds;
  out << "[thresholds]\nmax_current_fraction_warn = " << number(t.cycle.max_current_fraction_warn)
      << "\ngain_ci95_halfwidth_warn_percent = " << number(t.cycle.gain_ci95_halfwidth_warn_percent)
      << "\noffset_ci95_halfwidth_warn_deg = " << number(t.cycle.offset_ci95_halfwidth_warn_deg)
      << "\nstale_after_intervals = " << t.stale_after_intervals << "\n\n";
  const auto& r = config.retention;
  out << "[storage]\npath = " << toml_quoted(config.storage_path)
      << "\nretention_interval = " << duration(r.interval)
      << "\ntrace_max_age_days = " << number(r.trace_max_age_days)
      << "\nverdict_max_age_days = " << number(r.verdict_max_age_days)
      << "\ncycle_max_age_days = " << number(r.cycle_max_age_days) << "\n\n";
  const auto& n = config.network;
  out << "[dds]\ndomain = " << config.domain_id
      << "\nlocalhost_only = " << boolean(n.localhost_only)
      << "\ninterfaces = " << strings(n.interfaces) << "\npeers = " << strings(n.peers)
      << "\nliveliness_lease = " << duration(config.liveliness_lease)
      << "\ndiagnostics_period = " << duration(config.diagnostics_period)
      << "\ndiscovery_servers = " << strings(n.discovery_servers) << "\n\n";
  if (const auto& s = n.security) {
    out << "[dds.security]\nidentity_ca = " << toml_quoted(s->identity_ca)
        << "\ncertificate = " << toml_quoted(s->certificate)
        << "\nprivate_key = " << toml_quoted(s->private_key)
        << "\npermissions_ca = " << toml_quoted(s->permissions_ca)
        << "\ngovernance = " << toml_quoted(s->governance)
        << "\npermissions = " << toml_quoted(s->permissions) << "\n\n";
  }
  out << "[commands]\ntoken = " << toml_quoted(config.command_token) << "\n\n";
  out << "[synthetic]\ncycle_time = " << duration(config.synthetic_cycle_time) << "\n";
  return out.str();
}

}  // namespace gravitas::daemon::service
