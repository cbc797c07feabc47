#pragma once
// What a cycle is: a full calibration (calibration.hpp) or the quick check of the last one
// (quick_check.hpp). The store, the CLI and the journal spell them "calibration" and "check":
// to_string is the one table of the names.

#include <cstdint>
#include <string_view>

namespace gravitas::estimator {

enum class CycleKind : std::uint8_t { kCalibration, kCheck };

[[nodiscard]] constexpr std::string_view to_string(CycleKind kind) {
  return kind == CycleKind::kCheck ? "check" : "calibration";
}

}  // namespace gravitas::estimator
