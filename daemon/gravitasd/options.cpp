#include "daemon/gravitasd/options.hpp"

#include <stdexcept>
#include <string>

#include "daemon/dds/participant.hpp"
#include "daemon/store/database_path.hpp"
#include "daemon/time/duration.hpp"

namespace gravitas::daemon {

service::DaemonConfig resolve_config(const DaemonOptions& options) {
  const std::string file =
      service::config_file_to_read(options.config_file, service::default_config_path());
  service::DaemonConfig config;
  if (file.empty()) {
    config = service::parse_config(service::embedded_config(), "embedded default configuration");
  } else if (options.config_file.empty()) {
    config = service::load_config_file(
        file,
        "the default configuration file; fix it, or move it away to use the embedded default");
  } else {
    config = service::load_config_file(file);
  }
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
    config.domain_id = dds::ros_domain_id().value_or(0);
  }
  if (options.interval) {
    try {
      config.interval = time::parse_duration(*options.interval);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--interval: ") + e.what());
    }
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
    config.runner = service::parse_runner(*options.runner, config.source);
  }
  if (options.pace) {
    config.pace.mode = service::parse_pace(*options.pace, "command line", "--pace");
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
