#include "estimator/interval_prior.hpp"

#include <cmath>

#include "estimator/least_squares.hpp"
#include "plant/demand.hpp"

namespace gravitas::estimator {

double pooled_half_width(double se, int dof, double sigma0, double se_scale, int prior_dof) {
  GRAVITAS_DEMAND(std::isfinite(se) && se >= 0.0 && dof >= 1 && prior_dof >= 1 && sigma0 > 0.0 &&
                  se_scale > 0.0);
  const double scaled = se_scale * se;
  const double variance = (prior_dof * sigma0 * sigma0 + dof * scaled * scaled) / (prior_dof + dof);
  return student_t_975(prior_dof + dof) * std::sqrt(variance);
}

}  // namespace gravitas::estimator
