#include "daemon/store/connection.hpp"

#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <utility>

namespace gravitas::daemon::store {

namespace {

std::string_view hint_for(int code) {
  switch (code & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "the database stayed locked longer than the busy timeout; is another writer "
             "holding a long transaction?";
    case SQLITE_NOTADB:
      return "the file is not a SQLite database; check the --db path";
    case SQLITE_CORRUPT:
      return "the database file is corrupt; move it aside and restore a backup (gravitasd "
             "will start a new history)";
    case SQLITE_CANTOPEN:
      return "cannot open the file; check that it and its directory exist and are accessible";
    case SQLITE_READONLY:
      return "the database is read-only here; check file permissions";
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return "permission denied; check file permissions or use --db / GRAVITAS_DB";
    case SQLITE_FULL:
      return "the disk is full; free space on its file system";
    case SQLITE_IOERR:
      return "an I/O error occurred; check the disk";
    case SQLITE_CONSTRAINT:
      return "the data violates the schema (duplicate or dangling reference)";
    default:
      return "";
  }
}

}  // namespace

Connection::Connection(std::filesystem::path path, int flags) : path_(std::move(path)) {
  const int code = sqlite3_open_v2(path_.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (code != SQLITE_OK) {
    std::string message = "history database " + path_.string() + ": cannot open: " +
                          (db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(code));
    if (const auto hint = hint_for(code); !hint.empty()) {
      message += " (" + std::string(hint) + ")";
    }
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(message, code);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::~Connection() {
  // sqlite3_close_v2 defers the close until outstanding statements are finalised.
  sqlite3_close_v2(db_);
}

Connection::Connection(Connection&& other) noexcept
    : path_(std::move(other.path_)), db_(std::exchange(other.db_, nullptr)) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    path_ = std::move(other.path_);
    db_ = std::exchange(other.db_, nullptr);
  }
  return *this;
}

void Connection::fail(std::string_view context, int code) const {
  std::string message = "history database " + path_.string() + ": " + std::string(context) + ": " +
                        (db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(code));
  if (const auto hint = hint_for(code); !hint.empty()) {
    message += " (" + std::string(hint) + ")";
  }
  throw StoreError(message, code);
}

void Connection::execute(std::string_view sql, std::string_view context) const {
  const std::string text(sql);
  const int code = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr);
  if (code != SQLITE_OK) {
    fail(context, code);
  }
}

Statement Connection::prepare(std::string_view sql) const { return Statement(*this, sql); }

std::string Connection::query_text(std::string_view sql, std::string_view context) const {
  Statement statement(*this, sql);
  if (!statement.step()) {
    fail(context, SQLITE_ERROR);
  }
  return statement.column_text(0);
}

std::int64_t Connection::query_int(std::string_view sql, std::string_view context) const {
  Statement statement(*this, sql);
  if (!statement.step()) {
    fail(context, SQLITE_ERROR);
  }
  return statement.column_int64(0);
}

std::int64_t Connection::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

std::int64_t Connection::changes() const { return sqlite3_changes64(db_); }

bool Connection::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

Statement::Statement(const Connection& connection, std::string_view sql)
    : connection_(&connection) {
  const int code = sqlite3_prepare_v3(connection.handle(), sql.data(), static_cast<int>(sql.size()),
                                      0, &statement_, nullptr);
  if (code != SQLITE_OK) {
    connection.fail("preparing query", code);
  }
}

Statement::~Statement() { sqlite3_finalize(statement_); }

Statement::Statement(Statement&& other) noexcept
    : connection_(other.connection_), statement_(std::exchange(other.statement_, nullptr)) {}

Statement& Statement::bind(int index, double value) {
  if (!std::isfinite(value)) {
    return bind_null(index);
  }
  const int code = sqlite3_bind_double(statement_, index, value);
  if (code != SQLITE_OK) {
    connection_->fail("binding a value", code);
  }
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  const int code = sqlite3_bind_int64(statement_, index, value);
  if (code != SQLITE_OK) {
    connection_->fail("binding a value", code);
  }
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  const int code = sqlite3_bind_text64(statement_, index, value.data(), value.size(),
                                       SQLITE_TRANSIENT, SQLITE_UTF8);
  if (code != SQLITE_OK) {
    connection_->fail("binding a value", code);
  }
  return *this;
}

Statement& Statement::bind(int index, std::optional<double> value) {
  return value ? bind(index, *value) : bind_null(index);
}

Statement& Statement::bind(int index, std::optional<std::int64_t> value) {
  return value ? bind(index, *value) : bind_null(index);
}

Statement& Statement::bind_null(int index) {
  const int code = sqlite3_bind_null(statement_, index);
  if (code != SQLITE_OK) {
    connection_->fail("binding a value", code);
  }
  return *this;
}

int Statement::parameter_index(const char* name) const {
  return sqlite3_bind_parameter_index(statement_, name);
}

bool Statement::step() {
  const int code = sqlite3_step(statement_);
  if (code == SQLITE_ROW) {
    return true;
  }
  if (code == SQLITE_DONE) {
    return false;
  }
  connection_->fail("running query", code);
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

double Statement::column_double(int index) const {
  if (column_is_null(index)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return sqlite3_column_double(statement_, index);
}

std::int64_t Statement::column_int64(int index) const {
  return sqlite3_column_int64(statement_, index);
}

int Statement::column_int(int index) const { return sqlite3_column_int(statement_, index); }

std::string Statement::column_text(int index) const {
  const auto* text = sqlite3_column_text(statement_, index);
  if (text == nullptr) {
    return {};
  }
  return {reinterpret_cast<const char*>(text),
          static_cast<std::size_t>(sqlite3_column_bytes(statement_, index))};
}

bool Statement::column_is_null(int index) const {
  return sqlite3_column_type(statement_, index) == SQLITE_NULL;
}

std::optional<double> Statement::column_optional_double(int index) const {
  if (column_is_null(index)) {
    return std::nullopt;
  }
  return sqlite3_column_double(statement_, index);
}

std::optional<std::int64_t> Statement::column_optional_int64(int index) const {
  if (column_is_null(index)) {
    return std::nullopt;
  }
  return sqlite3_column_int64(statement_, index);
}

}  // namespace gravitas::daemon::store
