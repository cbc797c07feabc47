// clang-format off
// Measured on the simulated two-link (generated; do not edit) with:
//   gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 10 --fault-units 10 --jobs 2 --output diagnostics/measured_two_link.cpp
// Re-measure after any change to the estimator, the plant or the device model.
// Features, in this order per joint: gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m, viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion.
// A 0 is a feature that did not vary or is not available (no scale to standardise by).
#include "diagnostics/measured_models.hpp"

namespace gravitas::diagnostics {
namespace {

// Pooled within-unit cycle-to-cycle standard deviation, per joint.
constexpr double kSpread[] = {
    0.0004248, 0.001503, 3.543e-06, 1.025e-05, 3.537e-05, 0.0002764, 0.02905, 0.04055, 0.01633,
    0.0004328, 0.002149, 1.054e-06, 2.366e-06, 1.805e-05, 4.868e-05, 0.01426, 0.2286, 0.008563,
};

// Standardised shift of every joint's features, per (kind, faulty joint).
constexpr double kShift[][2 * kFeatureCount] = {
    {  // sensor_gain, joint 1
        -89.61, 0.111, -0.7772, -0.2429, 7.3, -0.09832, 0.1962, 0, 0.2527,
        -0.003444, -0.07738, 0.01085, -0.001663, -0.002301, -0.003222, 0.01524, 0, 0.09025,
    },
    {  // sensor_gain, joint 2
        0, 0.03764, 0, 0, 0, 0, 0, 0, 0,
        -103.8, -0.07741, -0.6373, 0.1317, 0.977, -0.925, 0.02127, 0.04374, 1.186,
    },
    {  // sensor_offset, joint 1
        -0.003529, 133.1, 0.1134, 0.06884, -3.152, -0.1056, -0.05302, -0.2466, 0.01987,
        -0.01801, -0.01396, 0.09564, 0.02063, -0.04508, -0.01304, -0.003455, 0, 0.7882,
    },
    {  // sensor_offset, joint 2
        0, 0.001347, 0, 0, 0, 0, 0, 0, 0,
        -0.0115, 93.04, 0.09228, 0.01944, -0.04577, -0.01707, -0.02204, 0, 0.7857,
    },
    {  // sensor_noise, joint 1
        0.6341, -2.084, 0.3566, -6.41, -2.37, -3.593, 34.18, 1.233, 63.1,
        -0.002752, 1.397, -0.004117, 0.002941, -0.01687, 0.004027, 0.01365, 0, -0.05465,
    },
    {  // sensor_noise, joint 2
        0, 1.345, 0, 0, 0, 0, 0, 0, 0,
        1.129, -4.92, -3.917, 2.394, -2.18, -0.66, 29.62, -2.143, 45.24,
    },
    {  // tendon_slack, joint 1
        0.06881, -0.01338, -0.09473, -0.03179, -0.03164, 0.04567, -0.003416, 0, 50.96,
        -0.003519, 0.006773, -0.001685, 0.004641, -0.007554, -0.009106, -0.00565, 0, -0.01157,
    },
    {  // tendon_slack, joint 2
        0, 0.006161, 0, 0, 0, 0, 0, 0, 0,
        -0.01332, -0.02694, 0.005916, 0.004417, 0.001963, 0.007243, 0.01539, 0.04374, 135.5,
    },
    {  // tendon_stiffness, joint 1
        0.86, 4.078, -4.914, -3.707, 3.762, 10.67, 0.04706, 0.4932, -6.397,
        0.0006023, -2.862, -0.007674, 0.01459, -0.05186, -0.01844, 0.01066, 0, -0.02418,
    },
    {  // tendon_stiffness, joint 2
        0, -0.5508, 0, 0, 0, 0, 0, 0, 0,
        -0.2284, 2.128, 0.8796, -5.129, -0.2359, 5.563, 4.526, -0.04374, -2.861,
    },
    {  // tendon_friction, joint 1
        -0.005327, 0.2442, -0.1954, -0.358, 95.18, 5.95, 0.3622, -0.2466, 0.4949,
        0.01129, -0.1782, -0.08316, -0.002862, -0.05692, 0.01104, 0.0162, 0.04374, -0.6637,
    },
    {  // tendon_friction, joint 2
        0, -0.08437, 0, 0, 0, 0, 0, 0, 0,
        -0.1864, 0.3024, 0.3331, -0.9884, 100.6, 15.82, 2.765, 0, 4.587,
    },
    {  // motor_torque, joint 1
        0.06042, 196.6, 9010, 76.02, 106.7, 3.809, 1.821, 0, 3.319,
        0.09856, -5882, -2.613, -0.02144, -0.9301, 0.1484, -0.2507, 0.3062, 0.89,
    },
    {  // motor_torque, joint 2
        0, -209.7, 0, 0, 0, 0, 0, 0, 0,
        0.003893, 146.6, 5901, 37.91, 105.8, 9.787, 3.634, -0.7436, 1.822,
    },
};

constexpr SignatureRow kRows[] = {
    {"sensor_gain", 1, kShift[0]},
    {"sensor_gain", 2, kShift[1]},
    {"sensor_offset", 1, kShift[2]},
    {"sensor_offset", 2, kShift[3]},
    {"sensor_noise", 1, kShift[4]},
    {"sensor_noise", 2, kShift[5]},
    {"tendon_slack", 1, kShift[6]},
    {"tendon_slack", 2, kShift[7]},
    {"tendon_stiffness", 1, kShift[8]},
    {"tendon_stiffness", 2, kShift[9]},
    {"tendon_friction", 1, kShift[10]},
    {"tendon_friction", 2, kShift[11]},
    {"motor_torque", 1, kShift[12]},
    {"motor_torque", 2, kShift[13]},
};

}  // namespace

extern const MeasuredModel kMeasuredTwoLink;
const MeasuredModel kMeasuredTwoLink{"two-link", 2, 360, "gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 10 --fault-units 10 --jobs 2 --output diagnostics/measured_two_link.cpp", kSpread, kRows};

}  // namespace gravitas::diagnostics
