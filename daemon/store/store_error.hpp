#pragma once
// The one exception type of the history store: the message names the database file, what was
// being done, what SQLite said, and what the operator can do about it. Its failure class says,
// as a type, whether waiting can help (a full disk, an I/O error, a lock held too long) or not.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gravitas::daemon::store {

enum class StoreFailure : std::uint8_t {
  kFull,  ///< SQLITE_FULL: the file system (or the database's page limit) is full
  kIo,    ///< SQLITE_IOERR_*: a read, write or sync failed (EIO, EFBIG, quota, ...)
  kBusy,  ///< SQLITE_BUSY / SQLITE_LOCKED past the busy timeout
  kOther  ///< anything else (corrupt, foreign or newer file, permissions, ...): waiting won't help
};

/// The class of an (extended) SQLite result code; 0 (found by gravitas itself) is kOther.
[[nodiscard]] StoreFailure classify_failure(int sqlite_code);
/// A space, an I/O error or a lock can come back by itself; the rest needs the operator.
[[nodiscard]] bool is_transient(StoreFailure failure);
/// "full", "io_error", "busy", "error": the name on the wire and in logs.
[[nodiscard]] std::string_view failure_name(StoreFailure failure);

class StoreError : public std::runtime_error {
 public:
  /// `sqlite_code` is the (extended) SQLite result code, or 0 for errors found by gravitas itself.
  StoreError(const std::string& message, int sqlite_code)
      : std::runtime_error(message), sqlite_code_(sqlite_code) {}
  [[nodiscard]] int sqlite_code() const { return sqlite_code_; }
  [[nodiscard]] StoreFailure failure() const { return classify_failure(sqlite_code_); }

 private:
  int sqlite_code_;
};

}  // namespace gravitas::daemon::store
