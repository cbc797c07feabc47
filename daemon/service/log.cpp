#include "daemon/service/log.hpp"

#include <unistd.h>

#include <atomic>
#include <string>

namespace gravitas::daemon::service {

namespace {
std::atomic<int> threshold{static_cast<int>(Priority::kInfo)};
}

void set_log_threshold(Priority lowest_kept) { threshold.store(static_cast<int>(lowest_kept)); }

void log(Priority priority, std::string_view message) {
  if (static_cast<int>(priority) > threshold.load()) {
    return;
  }
  std::string line = "<" + std::to_string(static_cast<int>(priority)) + ">";
  for (const char c : message) {
    line.push_back(c == '\n' ? ' ' : c);  // one record per line
  }
  line.push_back('\n');
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, line.data(), line.size());
}

}  // namespace gravitas::daemon::service
