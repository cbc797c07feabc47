#include "daemon/cli/time_parse.hpp"

#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>

#include "daemon/time/duration.hpp"

namespace gravitas::daemon::cli {

namespace {

constexpr double kEarliestUnixS = -62135596800.0;  // 0001-01-01T00:00:00Z
constexpr double kLatestUnixS = 253402300799.0;    // 9999-12-31T23:59:59Z

[[noreturn]] void reject(std::string_view text, const std::string& detail) {
  throw std::invalid_argument(
      "cannot read the time '" + std::string(text) + "'" + (detail.empty() ? "" : ": " + detail) +
      ". Use ISO 8601 (2024-05-01, 2024-05-01T12:00:00Z, 2024-05-01 12:00:00+02:00), "
      "@UNIX_SECONDS, "
      "now, today, yesterday, or a relative time (-1h, +30min, '2 days ago')");
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  return text;
}

bool ends_with_word(std::string_view text, std::string_view word, std::string_view& rest) {
  if (text.size() <= word.size() || text.substr(text.size() - word.size()) != word) {
    return false;
  }
  const auto before = text.substr(0, text.size() - word.size());
  if (!std::isspace(static_cast<unsigned char>(before.back()))) {
    return false;
  }
  rest = trim(before);
  return true;
}

// The CLI's spans may reach back across the whole range of years 1 to 9999.
constexpr time::SpanLimit kSpanLimit{
    .max = std::chrono::microseconds{10000LL * 31557600 * 1000 * 1000}, .spelled = "10000 years"};

/// "1h 30min", "2 days": the daemon's duration grammar (daemon/time), in seconds.
double span_seconds(std::string_view text) {
  return static_cast<double>(time::parse_span(text, kSpanLimit).count()) / 1e6;
}

/// span_seconds, or a refusal of `input` that says why the span is wrong.
double span_or_reject(std::string_view input, std::string_view text) {
  try {
    return span_seconds(text);
  } catch (const std::invalid_argument& error) {
    reject(input, "bad time span: " + std::string(error.what()));
  }
}

double local_midnight(double now, int day_offset) {
  const auto seconds = static_cast<std::time_t>(std::floor(now));
  std::tm local{};
  localtime_r(&seconds, &local);
  local.tm_hour = 0;
  local.tm_min = 0;
  local.tm_sec = 0;
  local.tm_mday += day_offset;
  local.tm_isdst = -1;
  return static_cast<double>(std::mktime(&local));
}

bool read_int(std::string_view text, std::size_t& pos, int width, int& out) {
  if (pos + static_cast<std::size_t>(width) > text.size()) {
    return false;
  }
  int value = 0;
  for (int i = 0; i < width; ++i) {
    const char c = text[pos + static_cast<std::size_t>(i)];
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      return false;
    }
    value = value * 10 + (c - '0');
  }
  pos += static_cast<std::size_t>(width);
  out = value;
  return true;
}

/// HH:MM[:SS[.fff]] at `pos`; fills hour, minute and (fractional) seconds.
bool read_clock(std::string_view text, std::size_t& pos, std::tm& tm, double& fraction) {
  if (!read_int(text, pos, 2, tm.tm_hour) || pos >= text.size() || text[pos] != ':') {
    return false;
  }
  ++pos;
  if (!read_int(text, pos, 2, tm.tm_min)) {
    return false;
  }
  if (pos < text.size() && text[pos] == ':') {
    ++pos;
    if (!read_int(text, pos, 2, tm.tm_sec)) {
      return false;
    }
    if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
      const std::size_t start = pos;
      ++pos;
      while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
        ++pos;
      }
      std::string digits("0.");
      digits.append(text.substr(start + 1, pos - start - 1));
      fraction = std::stod(digits);
    }
  }
  return tm.tm_hour <= 23 && tm.tm_min <= 59 && tm.tm_sec <= 60;
}

struct Zone {
  bool valid = false;
  bool local = true;  ///< no zone given: local time
  int offset_s = 0;   ///< seconds east of UTC when not local
};

/// Zone suffix at `pos`: nothing (local), Z, UTC, +HH, +HHMM or +HH:MM.
Zone read_zone(std::string_view text, std::size_t pos) {
  auto rest = trim(text.substr(pos));
  if (rest.empty()) {
    return {.valid = true, .local = true, .offset_s = 0};
  }
  if (rest == "Z" || rest == "z" || rest == "UTC" || rest == "utc") {
    return {.valid = true, .local = false, .offset_s = 0};
  }
  if (rest.front() != '+' && rest.front() != '-') {
    return {};
  }
  const int sign = rest.front() == '-' ? -1 : 1;
  std::size_t p = 1;
  int hours = 0;
  int minutes = 0;
  if (!read_int(rest, p, 2, hours)) {
    return {};
  }
  if (p < rest.size() && rest[p] == ':') {
    ++p;
  }
  if (p < rest.size() && !read_int(rest, p, 2, minutes)) {
    return {};
  }
  if (p != rest.size() || hours > 14 || minutes > 59) {
    return {};
  }
  return {.valid = true, .local = false, .offset_s = sign * (hours * 3600 + minutes * 60)};
}

std::optional<double> parse_absolute(std::string_view text, double now) {
  std::tm tm{};
  double fraction = 0.0;
  std::size_t pos = 0;
  int year = 0;
  int month = 0;
  int day = 0;
  if (read_int(text, pos, 4, year) && pos < text.size() && text[pos] == '-') {
    ++pos;
    if (!read_int(text, pos, 2, month) || pos >= text.size() || text[pos] != '-') {
      return std::nullopt;
    }
    ++pos;
    if (!read_int(text, pos, 2, day) || month < 1 || month > 12 || day < 1 || day > 31) {
      return std::nullopt;
    }
    tm.tm_year = year - 1900;
    tm.tm_mon = month - 1;
    tm.tm_mday = day;
    if (pos < text.size() && (text[pos] == 'T' || text[pos] == 't' || text[pos] == ' ')) {
      const std::size_t clock = pos + 1;
      std::size_t p = clock;
      if (read_clock(text, p, tm, fraction)) {
        pos = p;
      } else if (text[pos] != ' ') {
        return std::nullopt;
      }
    }
  } else {
    // HH:MM[:SS] alone: today, local time.
    pos = 0;
    const auto seconds = static_cast<std::time_t>(std::floor(now));
    localtime_r(&seconds, &tm);
    tm.tm_sec = 0;
    if (!read_clock(text, pos, tm, fraction)) {
      return std::nullopt;
    }
  }
  const auto zone = read_zone(text, pos);
  if (!zone.valid) {
    return std::nullopt;
  }
  // Reject days that do not exist (2024-02-30) by round-tripping through timegm.
  std::tm check = tm;
  const std::time_t as_utc = timegm(&check);
  if (check.tm_mday != tm.tm_mday || check.tm_mon != tm.tm_mon) {
    return std::nullopt;
  }
  if (!zone.local) {
    return static_cast<double>(as_utc) - zone.offset_s + fraction;
  }
  tm.tm_isdst = -1;
  return static_cast<double>(std::mktime(&tm)) + fraction;
}

}  // namespace

namespace {

double parse_time_unchecked(std::string_view input, double now) {
  const auto text = trim(input);
  if (text.empty()) {
    reject(input, "it is empty");
  }
  if (text == "now") return now;
  if (text == "today") return local_midnight(now, 0);
  if (text == "yesterday") return local_midnight(now, -1);
  if (text == "tomorrow") return local_midnight(now, 1);
  if (text.front() == '@') {
    double seconds = 0.0;
    const auto parsed = std::from_chars(text.data() + 1, text.data() + text.size(), seconds);
    if (parsed.ec != std::errc() || parsed.ptr != text.data() + text.size() ||
        !std::isfinite(seconds)) {
      reject(input, "expected Unix seconds (a finite number) after '@'");
    }
    return seconds;
  }
  if (text.front() == '-' || text.front() == '+') {
    const double span = span_or_reject(input, text.substr(1));
    return text.front() == '-' ? now - span : now + span;
  }
  std::string_view rest;
  if (ends_with_word(text, "ago", rest)) {
    return now - span_or_reject(input, rest);
  }
  if (ends_with_word(text, "left", rest)) {
    return now + span_or_reject(input, rest);
  }
  if (const auto absolute = parse_absolute(text, now)) {
    return *absolute;
  }
  bool is_span = true;
  try {
    (void)span_seconds(text);
  } catch (const std::invalid_argument&) {
    is_span = false;
  }
  if (is_span) {
    reject(input, "a bare time span is ambiguous; write '-" + std::string(text) + "' or '" +
                      std::string(text) + " ago'");
  }
  reject(input, "");
}

}  // namespace

double parse_time(std::string_view input, double now) {
  const double t = parse_time_unchecked(input, now);
  // A time outside the years 1..9999 is a typo, not a bound to clamp to.
  if (!std::isfinite(t) || t < kEarliestUnixS || t > kLatestUnixS) {
    reject(input, "it lies outside the years 1 to 9999 (Unix seconds " +
                      std::to_string(static_cast<long long>(kEarliestUnixS)) + " to " +
                      std::to_string(static_cast<long long>(kLatestUnixS)) + ")");
  }
  return t;
}

}  // namespace gravitas::daemon::cli
