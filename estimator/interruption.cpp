#include "estimator/interruption.hpp"

namespace gravitas::estimator {

std::string_view to_string(Interruption interruption) {
  switch (interruption) {
    case Interruption::kNone:
      return "none";
    case Interruption::kStopRequested:
      return "stop_requested";
    case Interruption::kMotionNotPermitted:
      return "motion_not_permitted";
    case Interruption::kTakenOver:
      break;
  }
  return "taken_over";
}

std::optional<Interruption> parse_interruption(std::string_view text) {
  for (const Interruption i : {Interruption::kNone, Interruption::kStopRequested,
                               Interruption::kMotionNotPermitted, Interruption::kTakenOver}) {
    if (text == to_string(i)) return i;
  }
  return std::nullopt;
}

}  // namespace gravitas::estimator
