#include "plant/driver/simulator_driver_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <stdexcept>

namespace gravitas::plant::simulator_driver {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\n");
  return s.substr(first, last - first + 1);
}

[[noreturn]] void bad(std::string_view key, const std::string& what) {
  throw std::invalid_argument("simulator driver_config: " + std::string(key) + " " + what);
}

double seconds(std::string_view key, const std::string& value) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < 0.0) {
    bad(key, "must be a non-negative number of seconds, not '" + value + "'");
  }
  return v;
}

}  // namespace

Config parse_config(std::string_view text) {
  Config config;
  std::set<std::string, std::less<>> seen;
  while (!text.empty()) {
    const auto semicolon = text.find(';');
    const std::string_view item = trim(text.substr(0, semicolon));
    text = semicolon == std::string_view::npos ? std::string_view{} : text.substr(semicolon + 1);
    if (item.empty()) continue;
    const auto equals = item.find('=');
    if (equals == std::string_view::npos) {
      bad(item, "has no value (write key=value; pairs separated by ';')");
    }
    const std::string_view key = trim(item.substr(0, equals));
    const std::string value(trim(item.substr(equals + 1)));
    if (!seen.emplace(key).second) bad(key, "is given twice");
    if (key == "model") {
      config.model = value;
    } else if (key == "seed") {
      char* end = nullptr;
      errno = 0;
      const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0' || errno != 0) {
        bad(key, "must be a non-negative integer, not '" + value + "'");
      }
      config.seed = v;
    } else if (key == "unit_variation") {
      if (value != "true" && value != "false") bad(key, "must be true or false");
      config.unit_variation = value == "true";
    } else if (key == "refuse_motion") {
      if (value.empty()) bad(key, "needs a reason");
      config.refuse_motion = value;
    } else if (key == "take_over_after_s") {
      config.take_over_after_s = seconds(key, value);
    } else if (key == "take_over_for_s") {
      config.take_over_for_s = seconds(key, value);
    } else if (key == "describe") {
      if (value != "true" && value != "false") bad(key, "must be true or false");
      config.describe = value == "true";
    } else if (key == "applied_file") {
      if (value.empty()) bad(key, "needs a path");
      config.applied_file = value;
    } else {
      bad(key,
          "is not a key of the simulator driver (model, seed, unit_variation, "
          "refuse_motion, take_over_after_s, take_over_for_s, applied_file, describe)");
    }
  }
  if (config.model.empty()) {
    bad("model", "is required (an embedded model such as two-link, or a device TOML file)");
  }
  return config;
}

}  // namespace gravitas::plant::simulator_driver
