// libFuzzer target: device files (plant::parse_device). A rejected input must end in
// std::invalid_argument; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "plant/device_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)gravitas::plant::parse_device(text, "fuzz.toml");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
