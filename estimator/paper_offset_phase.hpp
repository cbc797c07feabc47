#pragma once
// The paper's offset phase (internal to estimator/): both joints of a planar two-link together.

#include <Eigen/Core>
#include <string>

#include "estimator/calibration.hpp"
#include "estimator/calibration_io.hpp"

namespace gravitas::estimator::procedure {

// Paper phase 2 on a planar two-link chain: both joints on triangle waves, the composite adaptive
// law on the eq (11) expansion with the gains known, 9 parameters: a constant inertia matrix,
// viscous terms and (P1, Q1, P2, Q2) with P cos(phi) - Q sin(phi) = X cos(phi + E). The offsets
// follow from E1 = atan2(Q1, P1) and E12 = atan2(Q2, P2) and the known structure.
OffsetFit run_paper_offset_phase(const CalibrationModel& m, CalibrationData& data, Io& io,
                                 const std::vector<int>& moving, const std::vector<double>& gains,
                                 const std::vector<double>& coulomb_in, CalibrationResult& result);

}  // namespace gravitas::estimator::procedure
