// libFuzzer target: the CLI's time arguments (cli::parse_time). A rejected input must end in
// std::invalid_argument. "now" is fixed so a finding replays.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "daemon/cli/time_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr double kNowUnixS = 1714564800.0;  // 2024-05-01T12:00:00Z
  try {
    (void)gravitas::daemon::cli::parse_time(text, kNowUnixS);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
