#include "estimator/joint_status.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

namespace gravitas::estimator {

std::string_view joint_status_name(JointStatus status) {
  for (const auto& [value, name] : kJointStatusNames) {
    if (value == status) {
      return name;
    }
  }
  throw std::invalid_argument("joint status " + std::to_string(static_cast<int>(status)) +
                              " has no name (corrupt value)");
}

JointStatus parse_joint_status(std::string_view name) {
  for (const auto& [value, known] : kJointStatusNames) {
    if (known == name) {
      return value;
    }
  }
  throw std::invalid_argument("unknown joint status '" + std::string(name) +
                              "' (expected converged, not_converged, diverged, saturated or "
                              "unobservable)");
}

}  // namespace gravitas::estimator
