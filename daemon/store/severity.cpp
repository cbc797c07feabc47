#include "daemon/store/severity.hpp"

#include <stdexcept>
#include <string>

namespace gravitas::daemon::store {

std::string_view severity_name(Severity severity) {
  switch (severity) {
    case Severity::kOk:
      return "OK";
    case Severity::kWarn:
      return "WARN";
    case Severity::kError:
      return "ERROR";
    case Severity::kStale:
      return "STALE";
  }
  throw std::invalid_argument("severity " + std::to_string(static_cast<int>(severity)) +
                              " has no name (corrupt value)");
}

Severity parse_severity(std::string_view name) {
  for (const auto severity : {Severity::kOk, Severity::kWarn, Severity::kError, Severity::kStale}) {
    if (severity_name(severity) == name) {
      return severity;
    }
  }
  throw std::invalid_argument("unknown severity '" + std::string(name) +
                              "' (expected OK, WARN, ERROR or STALE)");
}

}  // namespace gravitas::daemon::store
