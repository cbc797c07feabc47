#include "diagnostics/measured_models.hpp"

#include <cmath>

namespace gravitas::diagnostics {

// Defined in the generated diagnostics/measured_<model>.cpp files.
extern const MeasuredModel kMeasuredTwoLink;
extern const MeasuredModel kMeasuredSixDof;

double spread_upper_bound_factor(int dof) {
  if (dof < 1) return 1.0;
  constexpr double kZ05 = -1.6448536269514722;  // the standard normal's 5 % quantile
  const double v = dof;
  const double a = 2.0 / (9.0 * v);
  const double cube = 1.0 - a + kZ05 * std::sqrt(a);
  const double chi2 = v * cube * cube * cube;
  return chi2 > 0.0 ? std::sqrt(v / chi2) : 1.0;
}

const MeasuredModel* measured_model(std::string_view device, int joint_count) {
  for (const MeasuredModel* m : {&kMeasuredTwoLink, &kMeasuredSixDof}) {
    if (m->device == device && m->joint_count == joint_count) return m;
  }
  return nullptr;
}

}  // namespace gravitas::diagnostics
