#include "daemon/store/transaction.hpp"

#include <sqlite3.h>

#include <atomic>

namespace gravitas::daemon::store {

namespace {

std::string next_savepoint_name() {
  static std::atomic<unsigned long> counter{0};
  return "gravitas_sp_" + std::to_string(counter.fetch_add(1));
}

}  // namespace

Transaction::Transaction(const Connection& connection) : connection_(&connection) {
  if (connection.in_transaction()) {
    savepoint_ = next_savepoint_name();
    connection.execute("SAVEPOINT " + savepoint_, "starting a nested transaction");
  } else {
    connection.execute("BEGIN IMMEDIATE", "starting a write transaction");
  }
}

Transaction::~Transaction() {
  if (done_) {
    return;
  }
  // Errors are ignored on purpose: this runs while another exception is propagating, and a
  // failed rollback leaves SQLite to roll back when the connection closes.
  if (savepoint_.empty()) {
    sqlite3_exec(connection_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  } else {
    const std::string sql = "ROLLBACK TO " + savepoint_ + "; RELEASE " + savepoint_;
    sqlite3_exec(connection_->handle(), sql.c_str(), nullptr, nullptr, nullptr);
  }
}

void Transaction::commit() {
  connection_->execute(savepoint_.empty() ? std::string("COMMIT") : "RELEASE " + savepoint_,
                       "committing");
  done_ = true;
}

}  // namespace gravitas::daemon::store
