#pragma once
// Scaling of a joint's sensor voltage to the unit interval (paper section 4.3): keeping the
// regressor's polynomial terms bounded by one tames the first seconds of adaptation.

#include "plant/device_description.hpp"

namespace gravitas::estimator {

/// s = (q_v - center_v) / half_range_v maps the joint limits [limit_min_v, limit_max_v] to [-1, 1].
struct SensorScaling {
  double center_v = 0.0;
  double half_range_v = 1.0;

  [[nodiscard]] double to_scaled(double q_v) const { return (q_v - center_v) / half_range_v; }
  [[nodiscard]] double to_volts(double s) const { return center_v + half_range_v * s; }
};

/// Scaling from the joint limits in volts. Throws std::invalid_argument if the limits are not
/// finite or not increasing.
[[nodiscard]] SensorScaling scaling_for_joint(const plant::JointDescription& joint);

}  // namespace gravitas::estimator
