#include "diagnostics/cycle_limits.hpp"

#include <cmath>
#include <cstdio>

namespace gravitas::diagnostics {
namespace {

double half_width(const estimator::Interval& ci) { return 0.5 * (ci[1] - ci[0]); }

std::string format(const char* pattern, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace

CycleFinding check_cycle_limits(const CycleLimits& limits, const estimator::JointResult& joint) {
  const double gain_hw_percent =
      100.0 * half_width(joint.gain_ci95_deg_per_v) / std::abs(joint.gain_deg_per_v);
  const double offset_hw_deg = half_width(joint.offset_ci95_deg);
  if (joint.max_current_fraction > limits.max_current_fraction_warn) {
    return {
        Level::kWarn,
        format("converged, but peak current at %.0f %% of the limit (warn above %.0f %%)",
               100.0 * joint.max_current_fraction, 100.0 * limits.max_current_fraction_warn),
        {{"max_current_fraction", joint.max_current_fraction, limits.max_current_fraction_warn}}};
  }
  if (gain_hw_percent > limits.gain_ci95_halfwidth_warn_percent) {
    return {Level::kWarn,
            format("converged, but gain uncertain: +/-%.3f %% (warn above %.3f %%)",
                   gain_hw_percent, limits.gain_ci95_halfwidth_warn_percent),
            {{"gain_ci95_halfwidth_percent", gain_hw_percent,
              limits.gain_ci95_halfwidth_warn_percent}}};
  }
  if (offset_hw_deg > limits.offset_ci95_halfwidth_warn_deg) {
    return {Level::kWarn,
            format("converged, but offset uncertain: +/-%.3f deg (warn above %.3f deg)",
                   offset_hw_deg, limits.offset_ci95_halfwidth_warn_deg),
            {{"offset_ci95_halfwidth_deg", offset_hw_deg, limits.offset_ci95_halfwidth_warn_deg}}};
  }
  if (!std::isfinite(joint.gain_deg_per_v) || !std::isfinite(joint.offset_deg)) {
    return {Level::kError,
            "converged without finite gain and offset: result not usable",
            {{"finite_estimates", 0.0, 1.0}}};
  }
  return {};
}

}  // namespace gravitas::diagnostics
