#pragma once
// The one exception type of the history store: the message names the database file, what was
// being done, what SQLite said, and what the operator can do about it.

#include <stdexcept>
#include <string>

namespace gravitas::daemon::store {

class StoreError : public std::runtime_error {
 public:
  /// `sqlite_code` is the (extended) SQLite result code, or 0 for errors found by gravitas itself.
  StoreError(const std::string& message, int sqlite_code)
      : std::runtime_error(message), sqlite_code_(sqlite_code) {}
  [[nodiscard]] int sqlite_code() const { return sqlite_code_; }

 private:
  int sqlite_code_;
};

}  // namespace gravitas::daemon::store
