#include "daemon/service/notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <string>

#include "daemon/service/log.hpp"

namespace gravitas::daemon::service {

namespace {

void notify(const std::string& state) {
  const int rc = sd_notify(0, state.c_str());
  if (rc < 0) {
    log(Priority::kWarning, "sd_notify failed (" + std::to_string(rc) + ") for: " + state);
  }
}

}  // namespace

Notifier::Notifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    // At least 1 ms, so a tiny WATCHDOG_USEC cannot make the main loop spin.
    watchdog_period_ = std::chrono::milliseconds(std::max<std::uint64_t>(usec / 2000, 1));
  }
}

void Notifier::ready(std::string_view status) { notify("READY=1\nSTATUS=" + std::string(status)); }

void Notifier::status(std::string_view status) { notify("STATUS=" + std::string(status)); }

void Notifier::watchdog() { notify("WATCHDOG=1"); }

void Notifier::stopping(std::string_view status) {
  notify("STOPPING=1\nSTATUS=" + std::string(status));
}

}  // namespace gravitas::daemon::service
