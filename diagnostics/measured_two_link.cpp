// clang-format off
// Measured on the simulated two-link (generated; do not edit) with:
//   gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 10 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp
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
    {  // sensor_gain, joint 1, magnitude 0.005
        -89.61, 0.111, -0.7772, -0.2429, 7.3, -0.09832, 0.1962, 0, 0.2527,
        -0.003444, -0.07738, 0.01085, -0.001663, -0.002301, -0.003222, 0.01524, 0, 0.09025,
    },
    {  // sensor_gain, joint 2, magnitude 0.005
        0, 0.03764, 0, 0, 0, 0, 0, 0, 0,
        -103.8, -0.07741, -0.6373, 0.1317, 0.977, -0.925, 0.02127, 0.04374, 1.186,
    },
    {  // sensor_gain, joint 1, magnitude 0.008
        -143.3, 0.1117, -1.246, -0.2961, 11.95, -0.263, 0.306, 0, 0.3928,
        -0.00324, -0.08169, 0.01361, 0.00128, -0.05649, 0.0007974, -0.002517, 0, 0.1296,
    },
    {  // sensor_gain, joint 2, magnitude 0.008
        0, 0.0576, 0, 0, 0, 0, 0, 0, 0,
        -166.1, -0.1128, -1.024, 0.2112, 1.625, -1.474, -0.005054, 0.175, 1.895,
    },
    {  // sensor_gain, joint 1, magnitude 0.0125
        -224.1, 0.2879, -1.886, -0.5056, 19.21, -0.4096, 0.435, 0, 0.6217,
        0.002949, -0.2067, 0.01583, 0.007641, -0.03976, -0.0005238, 0.001547, 0, 0.1944,
    },
    {  // sensor_gain, joint 2, magnitude 0.0125
        0, 0.08759, 0, 0, 0, 0, 0, 0, 0,
        -259.5, -0.166, -1.599, 0.3173, 2.518, -2.283, -0.01138, 0.175, 2.986,
    },
    {  // sensor_offset, joint 1, magnitude 0.2
        -0.003529, 133.1, 0.1134, 0.06884, -3.152, -0.1056, -0.05302, -0.2466, 0.01987,
        -0.01801, -0.01396, 0.09564, 0.02063, -0.04508, -0.01304, -0.003455, 0, 0.7882,
    },
    {  // sensor_offset, joint 2, magnitude 0.2
        0, 0.001347, 0, 0, 0, 0, 0, 0, 0,
        -0.0115, 93.04, 0.09228, 0.01944, -0.04577, -0.01707, -0.02204, 0, 0.7857,
    },
    {  // sensor_offset, joint 1, magnitude 0.32
        -0.00834, 212.9, 0.1827, 0.1078, -5.037, -0.1196, -0.02528, -0.2466, 0.03808,
        -0.02307, -0.02564, 0.1468, 0.03969, -0.006109, -0.0207, 0.005864, 0, 1.278,
    },
    {  // sensor_offset, joint 2, magnitude 0.32
        0, 0.005597, 0, 0, 0, 0, 0, 0, 0,
        -0.03011, 148.9, 0.1522, 0.04433, -0.02276, -0.02205, 0.001708, 0, 1.269,
    },
    {  // sensor_offset, joint 1, magnitude 0.5
        0.1032, 332.6, 0.191, 0.1647, -7.903, -0.1132, -0.03269, -0.2466, 0.06875,
        -0.04482, -0.0046, 0.2393, 0.05774, -0.02545, -0.02636, -0.01784, 0, 1.972,
    },
    {  // sensor_offset, joint 2, magnitude 0.5
        0, 0.009131, 0, 0, 0, 0, 0, 0, 0,
        -0.04733, 232.6, 0.2354, 0.06398, -0.02321, -0.03439, -0.03163, 0, 1.972,
    },
    {  // sensor_noise, joint 1, magnitude 3
        0.6341, -2.084, 0.3566, -6.41, -2.37, -3.593, 34.18, 1.233, 63.1,
        -0.002752, 1.397, -0.004117, 0.002941, -0.01687, 0.004027, 0.01365, 0, -0.05465,
    },
    {  // sensor_noise, joint 2, magnitude 3
        0, 1.345, 0, 0, 0, 0, 0, 0, 0,
        1.129, -4.92, -3.917, 2.394, -2.18, -0.66, 29.62, -2.143, 45.24,
    },
    {  // sensor_noise, joint 1, magnitude 4.8
        1.157, -1.118, -1.693, -15.26, -6.794, -8.089, 50.11, 32.55, 91.54,
        -9.663e-05, 0.6736, -0.009478, -0.004613, -0.04706, -0.001199, 0.004319, 0.04374, -0.1017,
    },
    {  // sensor_noise, joint 2, magnitude 4.8
        0, 2.017, 0, 0, 0, 0, 0, 0, 0,
        3.059, -7.214, -7.049, 3.283, -5.556, -4.08, 53.77, -1.006, 84.76,
    },
    {  // sensor_noise, joint 1, magnitude 7.5
        3.621, 19.78, -22.95, -41.56, -17.9, -21.43, 65.06, 311.7, 118.7,
        -0.005113, -14.02, -0.007852, 0.008558, -0.02642, 0.007378, 0.002929, 0, -0.125,
    },
    {  // sensor_noise, joint 2, magnitude 7.5
        0, 1.374, 0, 0, 0, 0, 0, 0, 0,
        4.024, -4.56, -6.705, 0.2168, -13.08, -5.309, 82.08, 5.773, 131.1,
    },
    {  // tendon_slack, joint 1, magnitude 0.3
        0.06881, -0.01338, -0.09473, -0.03179, -0.03164, 0.04567, -0.003416, 0, 50.96,
        -0.003519, 0.006773, -0.001685, 0.004641, -0.007554, -0.009106, -0.00565, 0, -0.01157,
    },
    {  // tendon_slack, joint 2, magnitude 0.3
        0, 0.006161, 0, 0, 0, 0, 0, 0, 0,
        -0.01332, -0.02694, 0.005916, 0.004417, 0.001963, 0.007243, 0.01539, 0.04374, 135.5,
    },
    {  // tendon_slack, joint 1, magnitude 0.48
        0.06062, -0.0127, -0.08523, -0.03255, -0.03411, 0.02827, -0.01593, 0, 61.57,
        -0.004017, 0.003722, 0.0002769, 0.006268, -0.01904, -0.01383, -0.004558, 0, 0.01208,
    },
    {  // tendon_slack, joint 2, magnitude 0.48
        0, 0.005682, 0, 0, 0, 0, 0, 0, 0,
        -0.01468, -0.02514, 0.006274, -0.004812, -0.005787, -0.0004756, 0.005801, 0, 161.5,
    },
    {  // tendon_slack, joint 1, magnitude 0.75
        0.1037, -0.01632, -0.1337, -0.06633, -0.02543, 0.07881, 0.02587, 0, 85.85,
        0.00407, 0.006904, -0.007067, 0.006474, -0.04246, -0.006758, 0.01496, 0, -0.00554,
    },
    {  // tendon_slack, joint 2, magnitude 0.75
        0, 0.007493, 0, 0, 0, 0, 0, 0, 0,
        -0.01046, -0.03176, -0.0002951, 0.005444, 0.001113, 0.004958, 0.01702, 0.08748, 197.1,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.5
        0.86, 4.078, -4.914, -3.707, 3.762, 10.67, 0.04706, 0.4932, -6.397,
        0.0006023, -2.862, -0.007674, 0.01459, -0.05186, -0.01844, 0.01066, 0, -0.02418,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.5
        0, -0.5508, 0, 0, 0, 0, 0, 0, 0,
        -0.2284, 2.128, 0.8796, -5.129, -0.2359, 5.563, 4.526, -0.04374, -2.861,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.8
        6.133, 7.561, -15.01, -14.07, 12.42, 47.81, 10.28, 1.233, 44.96,
        0.002771, -5.306, -0.01122, 0.00527, -0.0216, -0.00873, 0.01165, 0, -0.05953,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.8
        0, -2.096, 0, 0, 0, 0, 0, 0, 0,
        -0.2858, 8.198, 2.42, -19.26, -3.114, 26.52, 19.73, -1.793, -5.068,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        14.27, 10.05, -28.7, -29.37, 7.404, 97.37, 33.85, 2.959, 136,
        -0.004004, -7.053, 0.01165, 0.002943, -0.04138, 0.004174, -0.009476, 0, 0.08251,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, -289.7, 0, 0, 0, 0, 0, 0, 0,
        -4490, 4526, 6.484e+04, -183.4, -12.16, -19.09, 287, 30.62, 91.33,
    },
    {  // tendon_friction, joint 1, magnitude 0.3
        -0.005327, 0.2442, -0.1954, -0.358, 95.18, 5.95, 0.3622, -0.2466, 0.4949,
        0.01129, -0.1782, -0.08316, -0.002862, -0.05692, 0.01104, 0.0162, 0.04374, -0.6637,
    },
    {  // tendon_friction, joint 2, magnitude 0.3
        0, -0.08437, 0, 0, 0, 0, 0, 0, 0,
        -0.1864, 0.3024, 0.3331, -0.9884, 100.6, 15.82, 2.765, 0, 4.587,
    },
    {  // tendon_friction, joint 1, magnitude 0.48
        0.01236, 0.4156, -0.3631, -0.5809, 151.8, 9.606, 0.5575, -0.2466, 0.8401,
        0.01228, -0.3021, -0.1308, -0.0004891, -0.04147, 0.01467, 0.01941, 0.04374, -1.081,
    },
    {  // tendon_friction, joint 2, magnitude 0.48
        0, -0.1401, 0, 0, 0, 0, 0, 0, 0,
        -0.2688, 0.5083, 0.5063, -1.579, 161.2, 25.33, 4.36, 0, 7.482,
    },
    {  // tendon_friction, joint 1, magnitude 0.75
        0.04258, 0.5744, -0.5355, -0.8146, 235.6, 15.02, 0.8837, 0, 1.429,
        0.01841, -0.4137, -0.1982, -0.02561, -0.02816, 0.02996, 0.05413, 0, -1.676,
    },
    {  // tendon_friction, joint 2, magnitude 0.75
        0, -0.2314, 0, 0, 0, 0, 0, 0, 0,
        -0.3573, 0.8455, 0.7551, -2.646, 252.4, 39.31, 6.605, -0.175, 12.03,
    },
    {  // motor_torque, joint 1, magnitude 0.05
        0.06042, 196.6, 9010, 76.02, 106.7, 3.809, 1.821, 0, 3.319,
        0.09856, -5882, -2.613, -0.02144, -0.9301, 0.1484, -0.2507, 0.3062, 0.89,
    },
    {  // motor_torque, joint 2, magnitude 0.05
        0, -209.7, 0, 0, 0, 0, 0, 0, 0,
        0.003893, 146.6, 5901, 37.91, 105.8, 9.787, 3.634, -0.7436, 1.822,
    },
    {  // motor_torque, joint 1, magnitude 0.08
        0.1145, 312.8, 1.48e+04, 125, 173.4, 6.35, 2.912, 0.411, 5.433,
        -0.1215, -8101, -3.976, -0.4656, -1.753, 0.3199, 0.3283, 1.05, 1.968,
    },
    {  // motor_torque, joint 2, magnitude 0.08
        0, -348.9, 0, 0, 0, 0, 0, 0, 0,
        -0.122, 244, 9750, 62.63, 174.7, 16.07, 5.892, -1.312, 3.142,
    },
    {  // motor_torque, joint 1, magnitude 0.125
        0.182, 512.6, 2.375e+04, 200.9, 267.9, 9.882, 4.473, 0, 8.734,
        -0.1998, -1.851e+04, -11.06, -0.9387, -5.671, 0.5268, 0.6176, 2.274, 16.77,
    },
    {  // motor_torque, joint 2, magnitude 0.125
        0, -580.1, 0, 0, 0, 0, 0, 0, 0,
        -0.1397, 405.6, 1.602e+04, 103.1, 286.6, 26.73, 9.536, -3.718, 5.463,
    },
};

constexpr SignatureRow kRows[] = {
    {plant::FaultKind::kSensorGain, 1, kShift[0]},
    {plant::FaultKind::kSensorGain, 2, kShift[1]},
    {plant::FaultKind::kSensorGain, 1, kShift[2]},
    {plant::FaultKind::kSensorGain, 2, kShift[3]},
    {plant::FaultKind::kSensorGain, 1, kShift[4]},
    {plant::FaultKind::kSensorGain, 2, kShift[5]},
    {plant::FaultKind::kSensorOffset, 1, kShift[6]},
    {plant::FaultKind::kSensorOffset, 2, kShift[7]},
    {plant::FaultKind::kSensorOffset, 1, kShift[8]},
    {plant::FaultKind::kSensorOffset, 2, kShift[9]},
    {plant::FaultKind::kSensorOffset, 1, kShift[10]},
    {plant::FaultKind::kSensorOffset, 2, kShift[11]},
    {plant::FaultKind::kSensorNoise, 1, kShift[12]},
    {plant::FaultKind::kSensorNoise, 2, kShift[13]},
    {plant::FaultKind::kSensorNoise, 1, kShift[14]},
    {plant::FaultKind::kSensorNoise, 2, kShift[15]},
    {plant::FaultKind::kSensorNoise, 1, kShift[16]},
    {plant::FaultKind::kSensorNoise, 2, kShift[17]},
    {plant::FaultKind::kTendonSlack, 1, kShift[18]},
    {plant::FaultKind::kTendonSlack, 2, kShift[19]},
    {plant::FaultKind::kTendonSlack, 1, kShift[20]},
    {plant::FaultKind::kTendonSlack, 2, kShift[21]},
    {plant::FaultKind::kTendonSlack, 1, kShift[22]},
    {plant::FaultKind::kTendonSlack, 2, kShift[23]},
    {plant::FaultKind::kTendonStiffness, 1, kShift[24]},
    {plant::FaultKind::kTendonStiffness, 2, kShift[25]},
    {plant::FaultKind::kTendonStiffness, 1, kShift[26]},
    {plant::FaultKind::kTendonStiffness, 2, kShift[27]},
    {plant::FaultKind::kTendonStiffness, 1, kShift[28]},
    {plant::FaultKind::kTendonStiffness, 2, kShift[29]},
    {plant::FaultKind::kTendonFriction, 1, kShift[30]},
    {plant::FaultKind::kTendonFriction, 2, kShift[31]},
    {plant::FaultKind::kTendonFriction, 1, kShift[32]},
    {plant::FaultKind::kTendonFriction, 2, kShift[33]},
    {plant::FaultKind::kTendonFriction, 1, kShift[34]},
    {plant::FaultKind::kTendonFriction, 2, kShift[35]},
    {plant::FaultKind::kMotorTorque, 1, kShift[36]},
    {plant::FaultKind::kMotorTorque, 2, kShift[37]},
    {plant::FaultKind::kMotorTorque, 1, kShift[38]},
    {plant::FaultKind::kMotorTorque, 2, kShift[39]},
    {plant::FaultKind::kMotorTorque, 1, kShift[40]},
    {plant::FaultKind::kMotorTorque, 2, kShift[41]},
};

}  // namespace

extern const MeasuredModel kMeasuredTwoLink;
const MeasuredModel kMeasuredTwoLink{"two-link", 2, 360, "gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 10 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp", kSpread, kRows};

}  // namespace gravitas::diagnostics
