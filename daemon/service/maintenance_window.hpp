#pragma once
// schedule.window: the daily maintenance window to which scheduled full calibrations are
// restricted on a real device (it moves through its whole range for half a minute or more).
// "HH:MM-HH:MM" in the machine's local time, as systemd timers read times; a window may run past
// midnight ("22:00-02:00"). Pure: minutes of the day in, minutes out.

#include <optional>
#include <string>
#include <string_view>

namespace gravitas::daemon::service {

struct MaintenanceWindow {
  int start_min = 0;  ///< minute of the day it opens, 0..1439
  int end_min = 0;    ///< minute of the day it closes (exclusive), 0..1439, != start_min

  /// Whether minute `minute_of_day` (0..1439) is inside the window.
  [[nodiscard]] bool contains(int minute_of_day) const;
  /// Minutes from `minute_of_day` until the window next opens (0 when inside it).
  [[nodiscard]] int minutes_until_open(int minute_of_day) const;
  /// "02:00-04:00".
  [[nodiscard]] std::string to_string() const;

  bool operator==(const MaintenanceWindow&) const = default;
};

/// Parses "HH:MM-HH:MM". Throws std::invalid_argument saying what is wrong and what is expected.
[[nodiscard]] MaintenanceWindow parse_window(std::string_view text);

}  // namespace gravitas::daemon::service
