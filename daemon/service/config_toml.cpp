#include <toml++/toml.h>

#include <sstream>

#include "daemon/service/config.hpp"
#include "daemon/time/duration.hpp"

namespace gravitas::daemon::service {

namespace {

toml::array strings(const std::vector<std::string>& values) {
  toml::array out;
  for (const auto& value : values) {
    out.push_back(value);
  }
  return out;
}

std::string duration(std::chrono::milliseconds value) { return time::format_duration(value); }

}  // namespace

std::string to_toml(const DaemonConfig& config) {
  toml::table daemon{{"runner", std::string(to_string(config.runner))},
                     {"test_mode", config.test_mode},
                     {"cycles", static_cast<std::int64_t>(config.cycles)},
                     {"workers", static_cast<std::int64_t>(config.workers)}};
  toml::table schedule{{"interval", duration(config.interval)},
                       {"check_interval", duration(config.check_interval)},
                       {"jitter", config.jitter},
                       {"cycle_timeout", duration(config.cycle_timeout)}};
  toml::array devices;
  for (const auto& device : config.devices) {
    devices.push_back(toml::table{{"id", device.id},
                                  {"model", device.model},
                                  {"seed", static_cast<std::int64_t>(device.seed)},
                                  {"method", std::string(estimator::to_string(device.method))}});
  }
  const auto& t = config.thresholds;
  toml::table thresholds{
      {"max_current_fraction_warn", t.cycle.max_current_fraction_warn},
      {"gain_ci95_halfwidth_warn_percent", t.cycle.gain_ci95_halfwidth_warn_percent},
      {"offset_ci95_halfwidth_warn_deg", t.cycle.offset_ci95_halfwidth_warn_deg},
      {"stale_after_intervals", static_cast<std::int64_t>(t.stale_after_intervals)}};
  const auto& r = config.retention;
  toml::table storage{{"path", config.storage_path},
                      {"retention_interval", duration(r.interval)},
                      {"trace_max_age_days", r.trace_max_age_days},
                      {"verdict_max_age_days", r.verdict_max_age_days},
                      {"cycle_max_age_days", r.cycle_max_age_days}};
  toml::table dds{{"domain", static_cast<std::int64_t>(config.domain_id)},
                  {"localhost_only", config.network.localhost_only},
                  {"interfaces", strings(config.network.interfaces)},
                  {"peers", strings(config.network.peers)},
                  {"liveliness_lease", duration(config.liveliness_lease)},
                  {"diagnostics_period", duration(config.diagnostics_period)},
                  {"discovery_servers", strings(config.network.discovery_servers)}};
  if (const auto& s = config.network.security) {
    dds.insert("security", toml::table{{"identity_ca", s->identity_ca},
                                       {"certificate", s->certificate},
                                       {"private_key", s->private_key},
                                       {"permissions_ca", s->permissions_ca},
                                       {"governance", s->governance},
                                       {"permissions", s->permissions}});
  }
  toml::table root{
      {"daemon", std::move(daemon)},
      {"schedule", std::move(schedule)},
      {"device", std::move(devices)},
      {"thresholds", std::move(thresholds)},
      {"storage", std::move(storage)},
      {"dds", std::move(dds)},
      {"commands", toml::table{{"token", config.command_token}}},
      {"synthetic", toml::table{{"cycle_time", duration(config.synthetic_cycle_time)}}}};
  std::ostringstream out;
  out << "# gravitasd configuration in effect (file or embedded default, flags applied); "
         "gravitasd --config reads it back.\n"
      << toml::toml_formatter(root) << '\n';
  return out.str();
}

}  // namespace gravitas::daemon::service
