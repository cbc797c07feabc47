#pragma once
// Names of the adaptive estimate vector of a trace point (estimator::TracePoint::parameters),
// for plot legends and CSV headers. The layout is the estimator's regressor order:
//   gain phase    inertia, viscous, coulomb (only when the method has no friction phase),
//                 then the gravity polynomial's coefficients poly_c0 ... poly_cD (of s^0 ... s^D)
//   offset phase  (method paper) m11, m12, m22 (inertia matrix), viscous_1, viscous_2, then the
//                 gravity coefficients P1, Q1, P2, Q2
// The estimates are in the estimator's scaled units, not SI.

#include <cstddef>
#include <string>
#include <vector>

namespace gravitas::daemon::report {

/// `count` names for a trace point of `phase` ("gain", "offset", ...) calibrated with `method`
/// ("paper" or "default"); "p1", "p2", ... for a layout it does not know.
[[nodiscard]] std::vector<std::string> trace_parameter_names(const std::string& method,
                                                             const std::string& phase,
                                                             std::size_t count);

}  // namespace gravitas::daemon::report
