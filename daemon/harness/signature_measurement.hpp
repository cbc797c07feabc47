#pragma once
// Measures fault signatures on the simulated plant: how each fault kind on each joint moves every
// joint's calibration features, in units of their healthy cycle-to-cycle spread. The output is
// the table compiled into diagnostics/measured_signatures.cpp.

#include <string>
#include <vector>

#include "diagnostics/signatures.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::harness {

struct SignatureMeasurement {
  std::string device = "two-link";
  int healthy_seeds = 12;
  int fault_seeds = 6;
  std::uint64_t seed = 1;
  int jobs = 1;
  estimator::CalibrationOptions calibration;
};

[[nodiscard]] std::vector<diagnostics::Signature> measure_signatures(
    const SignatureMeasurement& settings);

/// C++ source of the table, ready for diagnostics/measured_signatures.cpp.
[[nodiscard]] std::string signatures_as_cpp(const std::string& device,
                                            const std::vector<diagnostics::Signature>& table,
                                            const std::string& command);

}  // namespace gravitas::daemon::harness
