#pragma once
// A joint's verdict from what the calibration procedure learned about it: a pure function of
// the evidence and the options, so every branch is tested on its own (tests/estimator/
// joint_verdict_test.cpp) instead of through minute-long calibrations.
//
// Checks run most specific cause first: a device that refused a lock, unlock or command makes
// the run meaningless (and a joint it would not lock is not braked); a stuck sensor or a tendon
// that does not pull explains everything after it (the later checks would fail too, for that
// reason); sample and current saturation make every estimate untrustworthy; then the gain phase,
// observability, settling, the offset fit, and last the consistency checks of a completed run.

#include <string>

#include "estimator/calibration.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/failure_cause.hpp"

namespace gravitas::estimator {

/// What the procedure learned about one observable joint. NaN: not available.
struct VerdictEvidence {
  std::string hardware_refusal;  ///< what the device refused (lock, unlock, command); empty: none
  bool stuck = false;            ///< a phase stopped on a stuck reading or an end stop
  FailureCause stuck_cause = FailureCause::kNone;
  std::string stuck_reason;
  std::string tendon_failure;  ///< what the antagonism test found; empty when both tendons pull
  long samples = 0;            ///< samples while the joint moved
  long bad_samples = 0;        ///< of them invalid or saturated
  long current_saturated_samples = 0;
  bool gain_phase_ok = false;  ///< friction, gain phase and gain recovery all completed
  JointStatus gain_phase_failure_status = JointStatus::kNotConverged;
  FailureCause gain_phase_failure_cause = FailureCause::kNone;
  std::string gain_phase_failure;
  double gravity_moment_n_m = kNotAvailable;  ///< fitted gravity torque amplitude
  double max_torque_n_m = 0.0;                ///< the drive's torque limit
  bool gain_settled = false;                  ///< the adaptive estimates settled online
  int gain_attempts = 1;
  bool offset_fit_ok = false;
  std::string offset_fit_reason;
  bool offset_identifiable = false;
  double gain_deg_per_v = kNotAvailable;
  double gain_sd_deg_per_v = kNotAvailable;  ///< the batch gain's standard deviation
  double torque_residual_rms_n_m = kNotAvailable;
  bool adaptive_gain_available = false;  ///< the polynomial's gain recovery succeeded
  double adaptive_gain_deg_per_v = kNotAvailable;
};

struct Verdict {
  JointStatus status = JointStatus::kNotConverged;
  FailureCause cause = FailureCause::kNone;
  std::string reason;  ///< for people; empty, or a note, when converged
};

[[nodiscard]] Verdict decide_verdict(const VerdictEvidence& evidence,
                                     const CalibrationOptions& options);

}  // namespace gravitas::estimator
