#include "diagnostics/health.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

namespace gravitas::diagnostics {
namespace {

constexpr std::array<std::pair<Level, std::string_view>, 4> kNames{{
    {Level::kOk, "OK"},
    {Level::kWarn, "WARN"},
    {Level::kError, "ERROR"},
    {Level::kStale, "STALE"},
}};

}  // namespace

std::string_view to_string(Level level) {
  for (const auto& [l, name] : kNames) {
    if (l == level) return name;
  }
  return "STALE";
}

std::optional<Level> level_from_string(std::string_view name) {
  for (const auto& [l, n] : kNames) {
    if (n == name) return l;
  }
  return std::nullopt;
}

std::optional<Level> level_from_wire(std::uint8_t value) {
  if (value > static_cast<std::uint8_t>(Level::kStale)) return std::nullopt;
  return static_cast<Level>(value);
}

std::string describe(const std::vector<Evidence>& evidence) {
  std::string out;
  for (const Evidence& e : evidence) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, "%.3g (threshold %.3g)", e.value, e.threshold);
    out += (out.empty() ? "" : "; ") + e.statistic + " = " + numbers;
  }
  return out;
}

DeviceHealth mark_stale(DeviceHealth health, const std::string& reason) {
  health.level = Level::kStale;
  health.message = reason;
  for (JointHealth& joint : health.joints) {
    joint.level = Level::kStale;
    joint.basis = Basis::kStale;
    joint.message = reason;
  }
  return health;
}

DeviceHealth device_error(DeviceHealth last, int joints, const std::string& reason) {
  if (last.joints.empty()) {
    for (int j = joints > 0 ? 1 : 0; j <= std::max(joints, 0); ++j) {
      JointHealth joint;
      joint.joint = j;
      last.joints.push_back(std::move(joint));
    }
  }
  for (JointHealth& joint : last.joints) {
    joint.level = Level::kError;
    joint.basis = Basis::kDeviceError;
    joint.message = reason;
  }
  last.level = Level::kError;
  last.message = reason;
  return last;
}

DeviceHealth interrupted(DeviceHealth last, int joints, const std::string& reason) {
  const std::string note = "calibration interrupted: " + reason;
  if (last.joints.empty()) {
    for (int j = 1; j <= joints; ++j) {
      JointHealth joint;
      joint.joint = j;
      joint.level = Level::kWarn;
      joint.basis = Basis::kInterrupted;
      joint.message = note + "; not verified yet";
      last.joints.push_back(std::move(joint));
    }
    summarise(last);
    last.message = note;
    return last;
  }
  for (JointHealth& joint : last.joints) {
    joint.basis = Basis::kInterrupted;
    joint.message = note + (joint.message.empty() ? "" : "; last verdict: " + joint.message);
  }
  summarise(last);
  last.message = note;
  return last;
}

void summarise(DeviceHealth& health) {
  int bad = 0;
  health.level = Level::kOk;
  for (const JointHealth& joint : health.joints) {
    health.level = std::max(health.level, joint.level);
    if (joint.level != Level::kOk) ++bad;
  }
  health.message = bad == 0
                       ? "all joints healthy"
                       : std::to_string(bad) + " joint(s) " + std::string(to_string(health.level));
}

}  // namespace gravitas::diagnostics
