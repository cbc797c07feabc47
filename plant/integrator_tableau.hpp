#pragma once
// The simulator's integrator: a six-stage explicit Runge-Kutta method of order 4 whose stability
// polynomial is exp(z) to order 4 plus z^5 / 128 + z^6 / 1152. On an undamped oscillation
// (z = i y) that leaves |R|^2 = 1 - 1.13e-5 y^10 + y^12 / 1152^2: the y^6 and y^8 terms that
// classical RK4 (y^6 / 72) and the best five-stage method (y^8 / 1728) keep are gone. The
// tendon-driven plant's fastest mode is a motor rotor on its tendon (two-link: 492 rad/s,
// y = 0.49 at one 1 ms step), and that mode's numerical damping is what limits energy
// conservation: classical RK4 needed three substeps (12 evaluations per millisecond) for the
// energy test, this method passes it with one step (6 evaluations) and a hundredfold margin
// (docs/PLANT.md, "Integration").
//
// How the tableau was found (docs/integrator_design.py reproduces it): Gauss-Newton with
// least-norm steps on the eight order conditions of order 4 and b^T A^3 c = 1/128,
// b^T A^4 c = 1/1152, started from Carpenter and Kennedy's five-stage fourth-order scheme
// (NASA TM-109112, 1994) with a sixth stage appended. Order-5 error norm 0.0017 (that scheme's:
// 0.0057); real-axis stability to z = -4.34; |R(i y)| <= 1 for y up to 3.
// tests/plant/integrator_tableau_test.cpp checks every condition.

#include <array>
#include <cstddef>

namespace gravitas::plant {

/// An explicit Runge-Kutta method: a[i][j] for j < i (the rest zero), weights b.
template <std::size_t Stages>
struct ButcherTableau {
  static constexpr std::size_t kStages = Stages;
  std::array<std::array<double, Stages>, Stages> a;
  std::array<double, Stages> b;
};

/// Classical RK4 (device key integrator = "rk4-classic"): kept so that a trace recorded with
/// it can still be reproduced (tests/plant/trace_regression_test.cpp).
inline constexpr ButcherTableau<4> kClassicRk4{
    {{{0.0, 0.0, 0.0, 0.0}, {0.5, 0.0, 0.0, 0.0}, {0.0, 0.5, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}}},
    {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0}};

/// The six-stage low-dissipation method above ("rk4-low-dissipation").
inline constexpr ButcherTableau<6> kLowDissipationRk4{
    {{
        {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
        {0.09028458513348982, 0.0, 0.0, 0.0, 0.0, 0.0},
        {-0.02651094118241638, 0.270970923467866, 0.0, 0.0, 0.0, 0.0},
        {0.34875272957531384, -0.6208665730306425, 0.738659147236395, 0.0, 0.0, 0.0},
        {-0.2380626759334427, 0.787651650728797, -0.44762333580331143, 0.6468823099883192, 0.0,
         0.0},
        {0.029280471347789546, 0.15527579319517598, 0.20019550271247707, 0.15723231339347768,
         0.33334371814337466, 0.0},
    }},
    {-0.0479602727022464, 0.26552913610658235, 0.12900389824221564, 0.2585968703005424,
     0.17206401637054158, 0.22276635168236433}};

}  // namespace gravitas::plant
