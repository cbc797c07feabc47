#pragma once
// The antagonism test (internal to estimator/): both motors of a joint pull harder together.

#include <Eigen/Core>
#include <string>

#include "estimator/calibration.hpp"
#include "estimator/calibration_io.hpp"

namespace gravitas::estimator::procedure {

// Antagonism test, with the joint held at mid-range (scaled 0) under PD with the gravity
// feed-forward `poly`: the same extra current on both motors of a healthy pull-pull drive raises
// both tendon tensions alike and leaves the net torque, and so the joint, where it was. A tendon
// that cannot pull (broken) lets the other one's extra tension act alone; the PD holds against it
// with a steady error, kp * error = the torque imbalance. Gravity-only excitation cannot show
// this: on two-link the drive only ever pulls against gravity, so the +q tendon of joint 1 is
// never needed during the gain phase. Returns the failure reason, empty when both tendons pull.
std::string antagonism_test(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly);

}  // namespace gravitas::estimator::procedure
