// libFuzzer target: durations in config files and flags (time::parse_duration, the grammar the
// CLI's relative times share). A rejected input must end in std::invalid_argument; an accepted
// one must be non-negative and read back unchanged from format_duration.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "daemon/time/duration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace grammar = gravitas::daemon::time;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::chrono::milliseconds duration{};
  try {
    duration = grammar::parse_duration(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (duration.count() < 0 ||
      grammar::parse_duration(grammar::format_duration(duration)) != duration) {
    std::abort();
  }
  return 0;
}
