#pragma once
// The string forms of a joint's self-test verdict, the one table of them. They are part of the
// calibration JSON contract, the history database and the DDS health, so they never change.

#include <array>
#include <string_view>
#include <utility>

#include "estimator/calibration_result.hpp"

namespace gravitas::estimator {

/// Every status with its name, in enum order.
inline constexpr std::array<std::pair<JointStatus, std::string_view>, 5> kJointStatusNames{{
    {JointStatus::kConverged, "converged"},
    {JointStatus::kNotConverged, "not_converged"},
    {JointStatus::kDiverged, "diverged"},
    {JointStatus::kSaturated, "saturated"},
    {JointStatus::kUnobservable, "unobservable"},
}};

/// "converged", "not_converged", "diverged", "saturated" or "unobservable".
[[nodiscard]] std::string_view joint_status_name(JointStatus status);

/// Inverse of joint_status_name. Throws std::invalid_argument naming the accepted values when
/// `name` is none of them.
[[nodiscard]] JointStatus parse_joint_status(std::string_view name);

}  // namespace gravitas::estimator
