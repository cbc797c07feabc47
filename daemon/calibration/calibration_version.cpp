#include "daemon/calibration/calibration_version.hpp"

#include <array>
#include <utility>

namespace gravitas::daemon::calibration {

namespace {

constexpr std::array<std::pair<Activation, std::string_view>, 2> kActivations{{
    {Activation::kCalibration, "calibration"},
    {Activation::kRollback, "rollback"},
}};

constexpr std::array<std::pair<ApplyStatus, std::string_view>, 3> kApplyStatuses{{
    {ApplyStatus::kApplied, "applied"},
    {ApplyStatus::kNotSupported, "not_supported"},
    {ApplyStatus::kFailed, "failed"},
}};

template <typename Enum, std::size_t N>
std::string_view name_in(const std::array<std::pair<Enum, std::string_view>, N>& table,
                         Enum value) {
  for (const auto& [e, name] : table) {
    if (e == value) return name;
  }
  return "unknown";
}

template <typename Enum, std::size_t N>
std::optional<Enum> parse_in(const std::array<std::pair<Enum, std::string_view>, N>& table,
                             std::string_view name) {
  for (const auto& [e, n] : table) {
    if (n == name) return e;
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(Activation activation) { return name_in(kActivations, activation); }
std::optional<Activation> parse_activation(std::string_view name) {
  return parse_in(kActivations, name);
}
std::string_view to_string(ApplyStatus status) { return name_in(kApplyStatuses, status); }
std::optional<ApplyStatus> parse_apply_status(std::string_view name) {
  return parse_in(kApplyStatuses, name);
}

estimator::CalibrationResult values_of(const estimator::CalibrationResult& result) {
  estimator::CalibrationResult values;
  values.device = result.device;
  values.method = result.method;
  values.status = result.status;
  values.gravity_model = result.gravity_model;
  for (const auto& joint : result.joints) {
    estimator::JointResult j;
    j.joint = joint.joint;
    j.status = joint.status;
    j.gain_deg_per_v = joint.gain_deg_per_v;
    j.offset_deg = joint.offset_deg;
    j.gain_ci95_deg_per_v = joint.gain_ci95_deg_per_v;
    j.offset_ci95_deg = joint.offset_ci95_deg;
    values.joints.push_back(std::move(j));
  }
  return values;
}

}  // namespace gravitas::daemon::calibration
