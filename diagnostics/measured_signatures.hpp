#pragma once
// Fault signatures measured on the simulated two-link with gravitas-harness (see the .cpp).

#include <vector>

#include "diagnostics/signatures.hpp"

namespace gravitas::diagnostics {

[[nodiscard]] std::vector<Signature> measured_two_link_signatures();

}  // namespace gravitas::diagnostics
