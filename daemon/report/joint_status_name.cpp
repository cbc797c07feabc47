#include "daemon/report/joint_status_name.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

namespace gravitas::daemon::report {

namespace {

using estimator::JointStatus;

constexpr std::array<std::pair<JointStatus, std::string_view>, 5> kNames{{
    {JointStatus::kConverged, "converged"},
    {JointStatus::kNotConverged, "not_converged"},
    {JointStatus::kDiverged, "diverged"},
    {JointStatus::kSaturated, "saturated"},
    {JointStatus::kUnobservable, "unobservable"},
}};

}  // namespace

std::string_view joint_status_name(JointStatus status) {
  for (const auto& [value, name] : kNames) {
    if (value == status) {
      return name;
    }
  }
  throw std::invalid_argument("joint status " + std::to_string(static_cast<int>(status)) +
                              " has no name (corrupt value)");
}

JointStatus parse_joint_status(std::string_view name) {
  for (const auto& [value, known] : kNames) {
    if (known == name) {
      return value;
    }
  }
  throw std::invalid_argument("unknown joint status '" + std::string(name) +
                              "' (expected converged, not_converged, diverged, saturated or "
                              "unobservable)");
}

}  // namespace gravitas::daemon::report
