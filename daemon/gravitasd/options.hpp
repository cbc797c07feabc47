#pragma once
// gravitasd's command line: the configuration file plus the flags that override it.

#include <optional>
#include <string>
#include <vector>

#include "daemon/service/config.hpp"

namespace gravitas::daemon {

struct DaemonOptions {
  std::string config_file;  ///< empty: service::default_config_path() if present, else embedded
  std::optional<std::string> db;
  std::optional<int> domain;
  std::optional<std::string> interval;
  std::optional<std::uint64_t> cycles;
  std::vector<std::string> devices;
  bool test_mode = false;
  std::optional<std::string> runner;
  std::optional<std::string> pace;
  bool verbose = false;
};

/// The configuration these options describe: the file (or embedded default) with the flags
/// applied, validated. Throws std::invalid_argument with a message for the user.
[[nodiscard]] service::DaemonConfig resolve_config(const DaemonOptions& options);

}  // namespace gravitas::daemon
