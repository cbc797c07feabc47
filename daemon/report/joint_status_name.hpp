#pragma once
// The string forms of a joint's self-test verdict. They are part of the calibration JSON contract
// and of the history database, so they never change.

#include <string_view>

#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::report {

/// "converged", "not_converged", "diverged", "saturated" or "unobservable".
[[nodiscard]] std::string_view joint_status_name(estimator::JointStatus status);

/// Inverse of joint_status_name. Throws std::invalid_argument naming the accepted values when
/// `name` is none of them.
[[nodiscard]] estimator::JointStatus parse_joint_status(std::string_view name);

}  // namespace gravitas::daemon::report
