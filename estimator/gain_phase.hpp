#pragma once
// The gain phase (internal to estimator/): composite adaptive control of one joint, the others
// locked, on the gravity polynomial in the sensor value (the paper's phase 1, eqs 12-16), with
// the sweeps recorded for the batch refinement.

#include <Eigen/Core>

#include "estimator/calibration.hpp"
#include "estimator/calibration_io.hpp"

namespace gravitas::estimator::procedure {

// The gain phase: composite adaptive control of one joint on the gravity polynomial.
struct GainPhaseOutcome {
  bool completed = false;
  Eigen::VectorXd final_estimate;  // period-averaged
  double converged_at_s = kNan;    // online detection
  double settled_after_s = kNan;   // retrospective band on the trace
  double visited_min = 0.0, visited_max = 0.0;
  double prediction_rms_n_m = kNan;
};

GainPhaseOutcome run_gain_phase(const CalibrationModel& m, CalibrationData& data, Io& io, int j,
                                double coulomb_n_m, CalibrationResult& result);

}  // namespace gravitas::estimator::procedure
