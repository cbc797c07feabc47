#include "daemon/service/maintenance_window.hpp"

#include <cstdio>
#include <stdexcept>

namespace gravitas::daemon::service {

namespace {

constexpr int kMinutesPerDay = 24 * 60;

int minute_of(std::string_view hhmm, std::string_view whole) {
  const auto bad = [&] {
    throw std::invalid_argument("\"" + std::string(whole) +
                                "\" is not a window: write \"HH:MM-HH:MM\" in local time, e.g. "
                                "\"02:00-04:00\" (it may pass midnight: \"22:00-02:00\")");
  };
  if (hhmm.size() != 5 || hhmm[2] != ':') bad();
  for (const std::size_t i : {0U, 1U, 3U, 4U}) {
    if (hhmm[i] < '0' || hhmm[i] > '9') bad();
  }
  const int hours = (hhmm[0] - '0') * 10 + (hhmm[1] - '0');
  const int minutes = (hhmm[3] - '0') * 10 + (hhmm[4] - '0');
  if (hours > 23 || minutes > 59) bad();
  return hours * 60 + minutes;
}

}  // namespace

bool MaintenanceWindow::contains(int minute_of_day) const {
  return start_min < end_min ? minute_of_day >= start_min && minute_of_day < end_min
                             : minute_of_day >= start_min || minute_of_day < end_min;
}

int MaintenanceWindow::minutes_until_open(int minute_of_day) const {
  if (contains(minute_of_day)) return 0;
  return (start_min - minute_of_day + kMinutesPerDay) % kMinutesPerDay;
}

std::string MaintenanceWindow::to_string() const {
  char text[48];
  std::snprintf(text, sizeof text, "%02d:%02d-%02d:%02d", start_min / 60, start_min % 60,
                end_min / 60, end_min % 60);
  return text;
}

MaintenanceWindow parse_window(std::string_view text) {
  const auto dash = text.find('-');
  if (dash == std::string_view::npos) {
    (void)minute_of("", text);  // throws the message
  }
  MaintenanceWindow window{minute_of(text.substr(0, dash), text),
                           minute_of(text.substr(dash + 1), text)};
  if (window.start_min == window.end_min) {
    throw std::invalid_argument("\"" + std::string(text) +
                                "\" opens and closes at the same minute: an empty window would "
                                "never calibrate (leave schedule.window out for no window)");
  }
  return window;
}

}  // namespace gravitas::daemon::service
