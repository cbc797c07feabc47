#pragma once
// Thin RAII wrappers over one SQLite connection and its prepared statements. Every failure
// throws StoreError with the file name and a hint for the operator. Not thread-safe: one
// connection per thread.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "daemon/store/store_error.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace gravitas::daemon::store {

class Statement;

class Connection {
 public:
  /// Opens `path` with sqlite3_open_v2 `flags` (SQLITE_OPEN_*). Throws StoreError.
  Connection(std::filesystem::path path, int flags);
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs one or more statements that return no rows of interest.
  void execute(std::string_view sql, std::string_view context) const;
  [[nodiscard]] Statement prepare(std::string_view sql) const;
  /// Value of a pragma or single-value query (first column of the first row), as text.
  [[nodiscard]] std::string query_text(std::string_view sql, std::string_view context) const;
  [[nodiscard]] std::int64_t query_int(std::string_view sql, std::string_view context) const;
  [[nodiscard]] std::int64_t last_insert_rowid() const;
  /// Rows changed by the last INSERT, UPDATE or DELETE.
  [[nodiscard]] std::int64_t changes() const;
  [[nodiscard]] bool in_transaction() const;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] sqlite3* handle() const { return db_; }
  /// Throws StoreError for SQLite result `code` while doing `context`.
  [[noreturn]] void fail(std::string_view context, int code) const;

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Connection& connection, std::string_view sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Parameters are 1-based. Non-finite doubles are stored as NULL ("not available").
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, std::optional<double> value);
  Statement& bind(int index, std::optional<std::int64_t> value);
  Statement& bind_null(int index);
  /// Index of a named parameter (":name"), 0 when the statement has none of that name.
  [[nodiscard]] int parameter_index(const char* name) const;

  /// Advances; true while a row is available. Throws StoreError on failure.
  bool step();
  /// Runs to completion, ignoring rows.
  void run();
  /// Makes the statement reusable and clears the bindings.
  void reset();

  /// Columns are 0-based. NULL reads as NaN / 0 / "" / nullopt.
  [[nodiscard]] double column_double(int index) const;
  [[nodiscard]] std::int64_t column_int64(int index) const;
  [[nodiscard]] int column_int(int index) const;
  [[nodiscard]] std::string column_text(int index) const;
  [[nodiscard]] bool column_is_null(int index) const;
  [[nodiscard]] std::optional<double> column_optional_double(int index) const;
  [[nodiscard]] std::optional<std::int64_t> column_optional_int64(int index) const;

 private:
  const Connection* connection_;
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace gravitas::daemon::store
