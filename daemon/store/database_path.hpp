#pragma once
// Where the history database lives. The daemon and the CLI resolve it the same way:
//   1. an explicit path (--db PATH),
//   2. the GRAVITAS_DB environment variable (unprivileged use, tests),
//   3. $STATE_DIRECTORY/history.db (systemd StateDirectory=gravitas; the first entry if several),
//   4. /var/lib/gravitas/history.db.

#include <filesystem>
#include <optional>
#include <string>

namespace gravitas::daemon::store {

inline constexpr const char* kDefaultDatabasePath = "/var/lib/gravitas/history.db";

/// Resolves the database path from the sources above; empty strings count as unset.
[[nodiscard]] std::filesystem::path resolve_database_path(
    const std::optional<std::string>& explicit_path);

}  // namespace gravitas::daemon::store
