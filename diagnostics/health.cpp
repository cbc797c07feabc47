#include "diagnostics/health.hpp"

#include <array>
#include <utility>

namespace gravitas::diagnostics {
namespace {

constexpr std::array<std::pair<Level, std::string_view>, 4> kNames{{
    {Level::kOk, "OK"},
    {Level::kWarn, "WARN"},
    {Level::kError, "ERROR"},
    {Level::kStale, "STALE"},
}};

}  // namespace

std::string_view to_string(Level level) {
  for (const auto& [l, name] : kNames) {
    if (l == level) return name;
  }
  return "STALE";
}

std::optional<Level> level_from_string(std::string_view name) {
  for (const auto& [l, n] : kNames) {
    if (n == name) return l;
  }
  return std::nullopt;
}

}  // namespace gravitas::diagnostics
