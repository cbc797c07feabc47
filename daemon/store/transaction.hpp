#pragma once
// A scoped write transaction: BEGIN IMMEDIATE at the outermost level (the write lock is taken
// up front, so the busy timeout applies and a read-then-write can never fail half-way with
// SQLITE_BUSY_SNAPSHOT), a SAVEPOINT when nested. Rolled back unless commit() was called, so an
// exception anywhere leaves the database as it was.

#include <string>

#include "daemon/store/connection.hpp"

namespace gravitas::daemon::store {

class Transaction {
 public:
  explicit Transaction(const Connection& connection);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// COMMIT (outermost) or RELEASE (nested). Throws StoreError; the destructor then rolls back.
  void commit();

 private:
  const Connection* connection_;
  std::string savepoint_;  ///< empty for the outermost transaction
  bool done_ = false;
};

}  // namespace gravitas::daemon::store
