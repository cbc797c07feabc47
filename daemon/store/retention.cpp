#include "daemon/store/retention.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace gravitas::daemon::store {

void validate(const RetentionPolicy& policy) {
  for (const auto& [limit, name] : {std::pair{policy.trace_max_age_days, "trace_max_age_days"},
                                    std::pair{policy.verdict_max_age_days, "verdict_max_age_days"},
                                    std::pair{policy.cycle_max_age_days, "cycle_max_age_days"}}) {
    if (limit && (!std::isfinite(*limit) || *limit < 0.0)) {
      throw std::invalid_argument(std::string("retention: ") + name +
                                  " must be a non-negative number of days");
    }
  }
  if (policy.batch_size < 1) {
    throw std::invalid_argument("retention: batch_size must be at least 1");
  }
}

}  // namespace gravitas::daemon::store
