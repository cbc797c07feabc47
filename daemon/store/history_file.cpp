#include "daemon/store/history_file.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "daemon/store/schema.hpp"

namespace gravitas::daemon::store {

namespace {

std::string hex(std::int64_t value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "0x%08llx",
                static_cast<unsigned long long>(static_cast<std::uint32_t>(value)));
  return buffer;
}

}  // namespace

int inspect_history(const Connection& connection, bool writer) {
  const std::string where = "history database " + connection.path().string();
  const auto application_id =
      connection.query_int("PRAGMA application_id", "reading the file header");
  const auto version = connection.query_int("PRAGMA user_version", "reading the schema version");
  const auto objects =
      connection.query_int("SELECT count(*) FROM sqlite_schema", "reading the schema");
  if (application_id != kApplicationId) {
    if (application_id == 0 && version == 0 && objects == 0) {
      if (!writer) {
        throw StoreError(where + " is empty: gravitasd has not written to it yet; check --db", 0);
      }
      return 0;
    }
    throw StoreError(where + " is a SQLite database but not a gravitas history (application_id " +
                         hex(application_id) + ", schema version " + std::to_string(version) +
                         ", " + std::to_string(objects) +
                         " schema objects); refusing to touch it: check --db / GRAVITAS_DB",
                     0);
  }
  if (version > kSchemaVersion) {
    throw StoreError(where + " has schema version " + std::to_string(version) +
                         ", newer than this gravitas understands (" +
                         std::to_string(kSchemaVersion) +
                         "); upgrade gravitas, or use another --db. The file was not changed.",
                     0);
  }
  if (version < 1 && !writer) {
    throw StoreError(where + " has no schema yet: gravitasd has not initialised it", 0);
  }
  return static_cast<int>(version);
}

void check_path(const std::filesystem::path& path, bool must_exist) {
  const std::string where = "history database " + path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw StoreError(where + " is a directory; give the path of the database file", 0);
  }
  if (must_exist) {
    if (!std::filesystem::exists(path, error)) {
      throw StoreError(where +
                           " does not exist: has gravitasd run yet? Point to the database with "
                           "--db PATH or GRAVITAS_DB",
                       SQLITE_CANTOPEN);
    }
    return;
  }
  const auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, error)) {
    throw StoreError(where + ": directory " + parent.string() +
                         " does not exist; create it or choose another path",
                     SQLITE_CANTOPEN);
  }
}

void check_wal_side_files(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  char header[20] = {};
  if (!file.read(header, sizeof header)) {
    return;  // too short to be WAL; inspect_history() reports what it is
  }
  const bool wal = header[18] == 2 && header[19] == 2;
  const auto shm = path.string() + "-shm";
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (wal && !std::filesystem::exists(shm) && access(parent.c_str(), W_OK) != 0) {
    throw StoreError("history database " + path.string() + " is in WAL mode but " + shm +
                         " is missing and " + parent.string() +
                         " is not writable for you: run gravitas as the daemon's user, or let "
                         "gravitasd open the file once (it keeps its -wal/-shm files)",
                     SQLITE_CANTOPEN);
  }
}

}  // namespace gravitas::daemon::store
