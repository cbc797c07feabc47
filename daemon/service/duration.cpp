#include "daemon/service/duration.hpp"

#include <cctype>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace gravitas::daemon::service {

namespace {

[[noreturn]] void bad(std::string_view text, const std::string& why) {
  throw std::invalid_argument("invalid duration '" + std::string(text) + "': " + why +
                              " (write e.g. 0, 500ms, 30s, 5m, 1h or 1h30m)");
}

}  // namespace

std::chrono::milliseconds parse_duration(std::string_view text) {
  if (text == "0") {
    return std::chrono::milliseconds{0};
  }
  if (text.empty()) {
    bad(text, "it is empty");
  }
  // The largest duration is the largest number of hours, so that every accepted duration has a
  // form that reads back (format_duration) and a sum cannot overflow.
  constexpr std::int64_t kMaxTotalMs =
      std::int64_t{std::numeric_limits<std::int32_t>::max()} * 3600 * 1000;
  std::int64_t total_ms = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isdigit(static_cast<unsigned char>(text[i])) == 0) {
      bad(text, "expected a number at position " + std::to_string(i + 1));
    }
    std::int64_t number = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) != 0) {
      number = number * 10 + (text[i] - '0');
      if (number > std::numeric_limits<std::int32_t>::max()) {
        bad(text, "the number is too large");
      }
      ++i;
    }
    std::size_t unit_end = i;
    while (unit_end < text.size() &&
           std::isalpha(static_cast<unsigned char>(text[unit_end])) != 0) {
      ++unit_end;
    }
    const std::string_view unit = text.substr(i, unit_end - i);
    std::int64_t scale = 0;
    if (unit == "ms") {
      scale = 1;
    } else if (unit == "s") {
      scale = 1000;
    } else if (unit == "m") {
      scale = 60 * 1000;
    } else if (unit == "h") {
      scale = 3600 * 1000;
    } else if (unit.empty()) {
      bad(text, "a unit is missing after " + std::to_string(number));
    } else {
      bad(text, "unknown unit '" + std::string(unit) + "'");
    }
    if (number * scale > kMaxTotalMs - total_ms) {
      bad(text, "the total is too large (at most " +
                    std::to_string(std::numeric_limits<std::int32_t>::max()) + "h)");
    }
    total_ms += number * scale;
    i = unit_end;
  }
  return std::chrono::milliseconds{total_ms};
}

std::string format_duration(std::chrono::milliseconds duration) {
  std::int64_t ms = duration.count();
  if (ms == 0) {
    return "0";
  }
  std::string out;
  const auto part = [&](std::int64_t scale, const char* unit) {
    if (ms >= scale) {
      out += std::to_string(ms / scale) + unit;
      ms %= scale;
    }
  };
  part(3600 * 1000, "h");
  part(60 * 1000, "m");
  part(1000, "s");
  part(1, "ms");
  return out;
}

}  // namespace gravitas::daemon::service
