#include "daemon/pace/pace_settings.hpp"

namespace gravitas::daemon::pace {

std::string_view to_string(PaceMode mode) {
  return mode == PaceMode::kRealtime ? "realtime" : "none";
}

std::optional<PaceMode> pace_mode_from_string(std::string_view text) {
  for (const PaceMode mode : {PaceMode::kNone, PaceMode::kRealtime}) {
    if (text == to_string(mode)) {
      return mode;
    }
  }
  return std::nullopt;
}

}  // namespace gravitas::daemon::pace
