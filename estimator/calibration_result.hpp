#pragma once
// The result of one calibration cycle: what the estimator found for every joint, and how sure it
// is. This is the record the history store keeps, the CLI prints and DDS publishes; its JSON form
// (daemon/report) is a contract. Plain data, no behaviour.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "estimator/failure_cause.hpp"
#include "estimator/interruption.hpp"

namespace gravitas::estimator {

/// Self-test verdict for one joint (string forms are the JSON contract).
enum class JointStatus : std::uint8_t {
  kConverged,     ///< "converged": estimates settled and passed every consistency check
  kNotConverged,  ///< "not_converged": estimates still wandering at the end of the phase
  kDiverged,      ///< "diverged": estimates or tracking error grew without bound
  kSaturated,     ///< "saturated": motors or sensor channels saturated, result not trusted
  kUnobservable,  ///< "unobservable": gravity cannot excite this joint in any lockable pose
};

inline constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

/// Closed 95 % interval [low, high] in the parameter's own unit.
using Interval = std::array<double, 2>;

struct JointResult {
  int joint = 0;  ///< 1-based joint number
  JointStatus status = JointStatus::kNotConverged;
  FailureCause cause = FailureCause::kNone;  ///< why the status is what it is, as a type
  std::string reason;  ///< the same for people (when converged: empty, or a note)

  double gain_deg_per_v = kNotAvailable;  ///< alpha in theta = alpha * q + beta
  double offset_deg = kNotAvailable;      ///< beta, relative to the kinematic zero of the joint
  Interval gain_ci95_deg_per_v{kNotAvailable, kNotAvailable};
  Interval offset_ci95_deg{kNotAvailable, kNotAvailable};
  /// The run's own standard errors and their degrees of freedom, before the model's measured
  /// error scale is pooled in (estimator/interval_prior.hpp). The offset's holds its block
  /// standard error and its up/down model-error distance in quadrature.
  double gain_se_deg_per_v = kNotAvailable;
  int gain_se_dof = 0;
  double offset_se_deg = kNotAvailable;
  int offset_se_dof = 0;
  double converged_after_s = kNotAvailable;  ///< simulated time from phase start to settling
  /// Offset fitted on the up-sweeps alone minus on the down-sweeps alone, degrees: model error the
  /// statistical spread does not see (offset_ci95_deg is widened by the share of it the joint
  /// fit keeps, see estimator/offset_fit.hpp, not by the split itself).
  double offset_split_deg = kNotAvailable;

  // Dynamic parameters of the single-joint equivalent (other joints locked), in joint units.
  double gravity_moment_n_m = kNotAvailable;  ///< m * l_c * g: peak gravity torque
  double inertia_kg_m2 = kNotAvailable;       ///< about the joint axis, motors reflected
  double coulomb_friction_n_m = kNotAvailable;
  double viscous_friction_n_m_s_per_rad = kNotAvailable;
  std::vector<double> polynomial;  ///< gravity polynomial coefficients in the scaled sensor value

  double torque_residual_rms_n_m = kNotAvailable;  ///< filtered-torque prediction error, RMS
  double max_current_fraction = kNotAvailable;     ///< peak |current| / limit during the cycle
  /// Backlash probe: RMS of the joint's velocity response to a load-reversing torque dither left
  /// after its mean and fundamental, over the fundamental's amplitude (dimensionless; it grows
  /// with free play in the transmission). Compared with the joint's own history, not a limit.
  double reversal_distortion = kNotAvailable;

  // Known only because the plant is simulated; NaN on real hardware.
  double true_gain_deg_per_v = kNotAvailable;
  double true_offset_deg = kNotAvailable;
};

/// One downsampled point of the parameter evolution (the data of the paper's Figure 1).
struct TracePoint {
  double time_s = 0.0;             ///< simulated time since the cycle started
  int joint = 0;                   ///< 1-based joint being estimated (0 for the joint-offset phase)
  std::string phase;               ///< "friction", "gain", "offset"
  std::vector<double> parameters;  ///< the adaptive estimate vector at that time
};

/// One term of the gravity-compensation model (estimator/gravity_compensation.hpp evaluates it):
/// a first moment along a CAD direction fixed in a joint's frame. Added by the estimator.
struct GravityTerm {
  int joint = 0;                      ///< 1-based joint whose frame carries the direction
  std::array<double, 3> direction{};  ///< unit vector in that joint's frame
  double first_moment_kg_m = kNotAvailable;
};

struct CalibrationResult {
  std::string device;  ///< device model name, e.g. "two-link"
  std::uint64_t seed = 0;
  std::string method;  ///< "paper" or "default"
  /// "ok" when every observable joint converged, "interrupted" when a stop ended the run before
  /// the procedure completed (see `interrupted`), else "failed".
  std::string status;
  /// A stop request ended the run early: its verdicts describe no calibration and callers must
  /// neither store nor diagnose it.
  bool interrupted = false;
  Interruption interruption = Interruption::kNone;  ///< why, when interrupted
  std::string interruption_reason;                  ///< the same for people
  /// Device time since the run started at which the interruption was seen; every joint was
  /// locked at that sample and no command followed.
  double interrupted_at_s = 0.0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;  ///< filled by the caller that owns a clock
  std::vector<JointResult> joints;
  std::vector<TracePoint> trace;
  /// Gravity-compensation model (empty when the offsets could not be fitted).
  std::vector<GravityTerm> gravity_model;
};

}  // namespace gravitas::estimator
