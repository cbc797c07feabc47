#include "daemon/store/severity.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace gravitas::daemon::store {

std::string_view severity_name(Severity severity) {
  const auto known = diagnostics::level_from_wire(static_cast<std::uint8_t>(severity));
  if (!known) {
    throw std::invalid_argument("severity " + std::to_string(static_cast<int>(severity)) +
                                " has no name (corrupt value)");
  }
  return diagnostics::to_string(*known);
}

Severity parse_severity(std::string_view name) {
  if (const auto level = diagnostics::level_from_string(name)) {
    return *level;
  }
  throw std::invalid_argument("unknown severity '" + std::string(name) +
                              "' (expected OK, WARN, ERROR or STALE)");
}

}  // namespace gravitas::daemon::store
