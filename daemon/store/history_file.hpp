#pragma once
// Checks on a history file before and right after it is opened: the path, the WAL side files a
// read-only connection needs, and whether the file is a gravitas history this binary
// understands. Each failure is a StoreError saying what is wrong and what to do.

#include <filesystem>

#include "daemon/store/connection.hpp"

namespace gravitas::daemon::store {

/// Refuses a directory; with `must_exist`, a missing file; otherwise a missing parent directory.
void check_path(const std::filesystem::path& path, bool must_exist);
/// A read-only connection to a WAL database needs its -shm file, or the right to create it.
/// gravitasd keeps the side files (SQLITE_FCNTL_PERSIST_WAL); this catches files written
/// otherwise, with a message instead of SQLite's "attempt to write a readonly database".
void check_wal_side_files(const std::filesystem::path& path);
/// Checks that the file is a gravitas history (or, for a `writer`, empty) and not newer than
/// this binary. Returns its schema version, 0 for an empty file.
[[nodiscard]] int inspect_history(const Connection& connection, bool writer);

}  // namespace gravitas::daemon::store
