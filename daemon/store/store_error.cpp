#include "daemon/store/store_error.hpp"

#include <sqlite3.h>

namespace gravitas::daemon::store {

StoreFailure classify_failure(int sqlite_code) {
  switch (sqlite_code & 0xff) {
    case SQLITE_FULL:
      return StoreFailure::kFull;
    case SQLITE_IOERR:
      return StoreFailure::kIo;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StoreFailure::kBusy;
    default:
      return StoreFailure::kOther;
  }
}

bool is_transient(StoreFailure failure) { return failure != StoreFailure::kOther; }

std::string_view failure_name(StoreFailure failure) {
  switch (failure) {
    case StoreFailure::kFull:
      return "full";
    case StoreFailure::kIo:
      return "io_error";
    case StoreFailure::kBusy:
      return "busy";
    case StoreFailure::kOther:
      break;
  }
  return "error";
}

}  // namespace gravitas::daemon::store
