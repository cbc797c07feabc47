// Not measured yet: gravitas-harness signatures --device six-dof --output
// diagnostics/measured_six_dof.cpp
#include "diagnostics/measured_models.hpp"

namespace gravitas::diagnostics {

extern const MeasuredModel kMeasuredSixDof;
const MeasuredModel kMeasuredSixDof{"six-dof", 6, "", {}, {}};

}  // namespace gravitas::diagnostics
