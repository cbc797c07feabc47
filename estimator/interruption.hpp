#pragma once
// Why a calibration or a quick check ended before its procedure completed. An interrupted run
// claims nothing about the device: it is recorded as such, never diagnosed.

#include <cstdint>
#include <optional>
#include <string_view>

namespace gravitas::estimator {

/// Why a run ended before its procedure completed.
enum class Interruption : std::uint8_t {
  kNone,
  kStopRequested,       ///< the caller asked it to stop (an abort command, a shutdown)
  kMotionNotPermitted,  ///< the device did not permit motion when a joint was to move
  kTakenOver,           ///< the device was taken over while a joint moved
};

/// "none", "stop_requested", "motion_not_permitted", "taken_over": the store's and DDS's
/// spelling.
[[nodiscard]] std::string_view to_string(Interruption interruption);

/// The inverse of to_string(); nullopt for any other text.
[[nodiscard]] std::optional<Interruption> parse_interruption(std::string_view text);

}  // namespace gravitas::estimator
