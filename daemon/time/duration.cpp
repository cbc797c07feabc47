#include "daemon/time/duration.hpp"

#include <array>
#include <cctype>
#include <optional>
#include <stdexcept>

namespace gravitas::daemon::time {

namespace {

constexpr std::int64_t kSecond = 1000 * 1000;
constexpr std::int64_t kDay = 86400 * kSecond;

constexpr std::array kUnits{
    Unit{"us", 1},
    Unit{"usec", 1},
    Unit{"ms", 1000},
    Unit{"msec", 1000},
    Unit{"s", kSecond},
    Unit{"sec", kSecond},
    Unit{"secs", kSecond},
    Unit{"second", kSecond},
    Unit{"seconds", kSecond},
    Unit{"m", 60 * kSecond},
    Unit{"min", 60 * kSecond},
    Unit{"mins", 60 * kSecond},
    Unit{"minute", 60 * kSecond},
    Unit{"minutes", 60 * kSecond},
    Unit{"h", 3600 * kSecond},
    Unit{"hr", 3600 * kSecond},
    Unit{"hrs", 3600 * kSecond},
    Unit{"hour", 3600 * kSecond},
    Unit{"hours", 3600 * kSecond},
    Unit{"d", kDay},
    Unit{"day", kDay},
    Unit{"days", kDay},
    Unit{"w", 7 * kDay},
    Unit{"week", 7 * kDay},
    Unit{"weeks", 7 * kDay},
    // 30.44 and 365.25 days are whole seconds, so every unit is a whole number of microseconds.
    Unit{"M", 2630016 * kSecond},
    Unit{"month", 2630016 * kSecond},
    Unit{"months", 2630016 * kSecond},
    Unit{"y", 31557600 * kSecond},
    Unit{"year", 31557600 * kSecond},
    Unit{"years", 31557600 * kSecond},
};

// The products of a part (number <= limit, unit <= one year, fraction < 10^18) exceed 64 bits
// before they are compared with the limit.
__extension__ using Wide = __int128;

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
bool is_alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

std::optional<std::int64_t> unit_microseconds(std::string_view name) {
  for (const auto& unit : kUnits) {
    if (unit.name == name) {
      return unit.microseconds;
    }
  }
  if (name.size() > 1) {
    std::string lower(name);
    for (auto& c : lower) {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    if (lower != name) {
      return unit_microseconds(lower);
    }
  }
  return std::nullopt;
}

[[noreturn]] void reason(const std::string& why) { throw std::invalid_argument(why); }

}  // namespace

std::span<const Unit> units() { return kUnits; }

std::chrono::microseconds parse_span(std::string_view text, SpanLimit limit) {
  std::size_t i = 0;
  std::size_t end = text.size();
  while (i < end && is_space(text[i])) ++i;
  while (end > i && is_space(text[end - 1])) --end;
  if (i == end) {
    reason("it is empty");
  }
  if (text.substr(i, end - i) == "0") {
    return std::chrono::microseconds{0};
  }
  const auto too_long = [&] {
    reason("it is longer than the maximum of " + std::string(limit.spelled));
  };
  const std::int64_t max = limit.max.count();
  std::int64_t total = 0;
  while (i < end) {
    if (!is_digit(text[i])) {
      reason("expected a number at position " + std::to_string(i + 1));
    }
    const std::size_t number_start = i;
    std::int64_t whole = 0;
    while (i < end && is_digit(text[i])) {
      whole = whole * 10 + (text[i] - '0');
      if (whole > max) {  // every unit is at least 1us
        too_long();
      }
      ++i;
    }
    std::string_view fraction;
    if (i < end && text[i] == '.') {
      ++i;
      const std::size_t fraction_start = i;
      while (i < end && is_digit(text[i])) ++i;
      if (i == fraction_start) {
        reason("expected a digit after the '.' at position " + std::to_string(i));
      }
      fraction = text.substr(fraction_start, i - fraction_start);
      while (!fraction.empty() && fraction.back() == '0') fraction.remove_suffix(1);
    }
    const std::string_view number = text.substr(number_start, i - number_start);
    while (i < end && is_space(text[i])) ++i;
    const std::size_t unit_start = i;
    while (i < end && is_alpha(text[i])) ++i;
    const std::string_view unit_name = text.substr(unit_start, i - unit_start);
    if (unit_name.empty()) {
      reason("a unit is missing after " + std::string(number) + ": add one, e.g. " +
             std::string(number) + "s (a bare number could be seconds, minutes or milliseconds)");
    }
    const auto unit = unit_microseconds(unit_name);
    if (!unit) {
      reason("unknown unit '" + std::string(unit_name) +
             "' (units: us, ms, s, sec, m, min, h, hr, d, w, M, y and their spelled-out forms)");
    }
    Wide part = static_cast<Wide>(whole) * *unit;
    if (!fraction.empty()) {
      const auto finer = [&] {
        reason("'" + std::string(number) + std::string(unit_name) +
               "' is finer than a microsecond");
      };
      if (fraction.size() > 18) {
        finer();
      }
      Wide numerator = 0;
      Wide denominator = 1;
      for (const char c : fraction) {
        numerator = numerator * 10 + (c - '0');
        denominator *= 10;
      }
      numerator *= *unit;
      if (numerator % denominator != 0) {
        finer();
      }
      part += numerator / denominator;
    }
    if (part > max - total) {
      too_long();
    }
    total += static_cast<std::int64_t>(part);
    while (i < end && is_space(text[i])) ++i;
  }
  return std::chrono::microseconds{total};
}

std::chrono::milliseconds parse_duration(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("invalid duration '" + std::string(text) + "': " + why +
                                " (write e.g. 0, 500ms, 30s, 5m, 10min, 1h or 1h30m)");
  };
  std::chrono::microseconds span{};
  try {
    span = parse_span(text, {.max = kMaxDuration, .spelled = "168h (7 days)"});
  } catch (const std::invalid_argument& error) {
    bad(error.what());
  }
  if (span.count() % 1000 != 0) {
    bad("it is finer than a millisecond, the daemon's resolution");
  }
  return std::chrono::duration_cast<std::chrono::milliseconds>(span);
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

}  // namespace gravitas::daemon::time
