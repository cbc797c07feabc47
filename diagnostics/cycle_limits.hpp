#pragma once
// Limits on a converged cycle's own figures, beside drift: how hard the motors worked and how
// wide the 95 % intervals came out. A joint past one converged, but its result is doubtful (WARN);
// a converged joint without a finite gain and offset has no usable result (ERROR). Pure.

#include <string>
#include <vector>

#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::diagnostics {

/// Defaults above what healthy units of every shipped model give (docs/DAEMON.md: six-dof joint
/// 5's offset half-width reached 0.485 deg over 16 units, two-link's 0.193 deg over 300).
struct CycleLimits {
  double max_current_fraction_warn = 1.0;         ///< peak |current| / limit
  double gain_ci95_halfwidth_warn_percent = 0.5;  ///< of |gain|
  double offset_ci95_halfwidth_warn_deg = 0.75;
};

/// What the limits say of one joint.
struct CycleFinding {
  Level level = Level::kOk;
  std::string message;             ///< empty when OK
  std::vector<Evidence> evidence;  ///< the figure past its limit
};

/// The first limit `joint` is past, checked in the order peak current, gain interval, offset
/// interval, finite estimates. Precondition: the joint converged (other statuses are the
/// self-test's verdict, not these limits').
[[nodiscard]] CycleFinding check_cycle_limits(const CycleLimits& limits,
                                              const estimator::JointResult& joint);

}  // namespace gravitas::diagnostics
