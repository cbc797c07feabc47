#include "daemon/gravitasd/options.hpp"

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "daemon/service/duration.hpp"
#include "daemon/store/database_path.hpp"

namespace gravitas::daemon {

namespace {

// ROS 2's variable, honoured when neither --domain nor dds.domain gives the domain.
std::optional<int> ros_domain_id() {
  const char* value = std::getenv("ROS_DOMAIN_ID");
  if (value == nullptr || *value == '\0') {
    return std::nullopt;
  }
  const std::string text(value);
  if (text.size() > 3 || text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(text) > 232) {
    throw std::invalid_argument("ROS_DOMAIN_ID '" + text +
                                "' is not a DDS domain id 0..232 (unset it, or give --domain)");
  }
  return std::stoi(text);
}

}  // namespace

service::DaemonConfig resolve_config(const DaemonOptions& options) {
  service::DaemonConfig config =
      options.config_file.empty()
          ? service::parse_config(service::embedded_config(), "embedded default configuration")
          : service::load_config_file(options.config_file);
  if (options.db) {
    config.storage_path = *options.db;
  }
  if (options.domain) {
    if (*options.domain < 0 || *options.domain > 232) {
      throw std::invalid_argument("--domain " + std::to_string(*options.domain) +
                                  " is out of range: use 0..232");
    }
    config.domain_id = *options.domain;
    config.domain_given = true;
  }
  if (!config.domain_given) {
    config.domain_id = ros_domain_id().value_or(0);
  }
  if (options.interval) {
    config.interval = service::parse_duration(*options.interval);
  }
  if (options.cycles) {
    config.cycles = *options.cycles;
  }
  if (!options.devices.empty()) {
    config.devices.clear();
    for (std::size_t i = 0; i < options.devices.size(); ++i) {
      config.devices.push_back(service::parse_device_flag(options.devices[i], i));
    }
  }
  if (options.test_mode) {
    config.test_mode = true;
  }
  if (options.runner) {
    config.runner = *options.runner;
  }
  // --db, else storage.path, else $GRAVITAS_DB, $STATE_DIRECTORY/history.db, /var/lib/gravitas.
  config.storage_path =
      store::resolve_database_path(config.storage_path.empty()
                                       ? std::nullopt
                                       : std::optional<std::string>(config.storage_path))
          .string();
  service::validate(config);
  return config;
}

}  // namespace gravitas::daemon
