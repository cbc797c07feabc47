// libFuzzer target: durations in config files and flags (service::parse_duration). A rejected
// input must end in std::invalid_argument; an accepted one must be non-negative and read back
// unchanged from format_duration.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "daemon/service/duration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace service = gravitas::daemon::service;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::chrono::milliseconds duration{};
  try {
    duration = service::parse_duration(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (duration.count() < 0 ||
      service::parse_duration(service::format_duration(duration)) != duration) {
    std::abort();
  }
  return 0;
}
