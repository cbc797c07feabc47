#pragma once
// The service-manager protocol (sd_notify via libsystemd): READY=1, STATUS=, WATCHDOG=1,
// STOPPING=1. Without NOTIFY_SOCKET every call is a no-op, so the daemon runs the same outside
// systemd.

#include <chrono>
#include <optional>
#include <string_view>

namespace gravitas::daemon::service {

class Notifier {
 public:
  /// Reads WATCHDOG_USEC (and WATCHDOG_PID) once.
  Notifier();

  void ready(std::string_view status);
  void status(std::string_view status);
  void watchdog();
  void stopping(std::string_view status);

  /// Half of WATCHDOG_USEC, when systemd asked for keep-alives.
  [[nodiscard]] std::optional<std::chrono::milliseconds> watchdog_period() const {
    return watchdog_period_;
  }

 private:
  std::optional<std::chrono::milliseconds> watchdog_period_;
};

}  // namespace gravitas::daemon::service
