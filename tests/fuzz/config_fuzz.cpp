// libFuzzer target: gravitasd's TOML configuration (parse_config, then validate).
// A rejected input must end in std::invalid_argument; anything else (another exception, a
// sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "daemon/service/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto config = gravitas::daemon::service::parse_config(text, "fuzz.toml");
    gravitas::daemon::service::validate(config);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
