#include "estimator/sensor_scaling.hpp"

#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {

SensorScaling scaling_for_joint(const plant::JointDescription& joint) {
  if (!std::isfinite(joint.limit_min_v) || !std::isfinite(joint.limit_max_v) ||
      joint.limit_max_v <= joint.limit_min_v) {
    throw std::invalid_argument("joint '" + joint.name +
                                "': limit_min_v must be finite and below limit_max_v");
  }
  return SensorScaling{0.5 * (joint.limit_min_v + joint.limit_max_v),
                       0.5 * (joint.limit_max_v - joint.limit_min_v)};
}

}  // namespace gravitas::estimator
