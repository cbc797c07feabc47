#include "daemon/store/database_path.hpp"

#include <cstdlib>

namespace gravitas::daemon::store {

std::filesystem::path resolve_database_path(const std::optional<std::string>& explicit_path) {
  if (explicit_path && !explicit_path->empty()) {
    return *explicit_path;
  }
  if (const char* env = std::getenv("GRAVITAS_DB"); env != nullptr && *env != '\0') {
    return env;
  }
  if (const char* state = std::getenv("STATE_DIRECTORY"); state != nullptr && *state != '\0') {
    // systemd passes a colon-separated list when StateDirectory= names several directories.
    std::string first(state);
    first = first.substr(0, first.find(':'));
    return std::filesystem::path(first) / "history.db";
  }
  return kDefaultDatabasePath;
}

}  // namespace gravitas::daemon::store
