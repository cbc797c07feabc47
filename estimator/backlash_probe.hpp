#pragma once
// The backlash probe (internal to estimator/): a load-reversing torque dither at rest.

#include <Eigen/Core>
#include <string>

#include "estimator/calibration.hpp"
#include "estimator/calibration_io.hpp"

namespace gravitas::estimator::procedure {

// Backlash probe (load-reversal dither). A cable that slips on its drum leaves free play between
// motor and link; it shows only while the tendon load changes sign, and the gain phase never
// reverses it on two-link (the drive always pulls against gravity). At the pose of least gravity
// load inside the swept range, a sinusoidal torque of reversal_load_ratio times that load is
// added to the PD hold, so the load reverses once a period. A tight transmission answers almost
// linearly; free play adds a dead interval and an impact at each reversal, and with them
// harmonics, rattle and wander. The result is the RMS of the velocity response left after its
// mean and fundamental are removed, divided by the fundamental amplitude (dimensionless, NaN
// when the probe could not run). It includes the sensor noise, so it has no absolute threshold:
// the diagnostics watch it against the joint's own healthy baseline. It starts wherever the
// joint is (moving or not) and ends at rest at mid-range, whether or not it could run.
double reversal_probe(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly,
                      double visited_min, double visited_max);

}  // namespace gravitas::estimator::procedure
