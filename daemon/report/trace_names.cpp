#include "daemon/report/trace_names.hpp"

#include "estimator/calibration.hpp"

namespace gravitas::daemon::report {

std::vector<std::string> trace_parameter_names(const std::string& method, const std::string& phase,
                                               std::size_t count) {
  std::vector<std::string> names;
  const auto parsed = estimator::method_from_string(method);
  if (phase == "gain" && parsed) {
    names = {"inertia", "viscous"};
    if (estimator::options_for(*parsed).friction.periods == 0) names.emplace_back("coulomb");
    for (std::size_t i = 0; names.size() < count; ++i) {
      names.push_back("poly_c" + std::to_string(i));
    }
  } else if (phase == "offset" && count == 9) {
    names = {"m11", "m12", "m22", "viscous_1", "viscous_2", "P1", "Q1", "P2", "Q2"};
  }
  if (names.size() != count) {
    names.clear();
    for (std::size_t i = 1; i <= count; ++i) names.push_back("p" + std::to_string(i));
  }
  return names;
}

}  // namespace gravitas::daemon::report
