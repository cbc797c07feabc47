// clang-format off
// Measured on the simulated two-link (generated; do not edit) with:
//   gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 20 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp
// Re-measure after any change to the estimator, the plant or the device model.
// Features, in this order per joint: gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, friction_at_sweep_n_m, viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion.
// A 0 is a feature that did not vary or is not available (no scale to standardise by).
#include "diagnostics/measured_models.hpp"

namespace gravitas::diagnostics {
namespace {

// Pooled within-unit cycle-to-cycle standard deviation, per joint.
constexpr double kSpread[] = {
    0.0007022, 0.002624, 5.85e-06, 1.773e-05, 7.508e-06, 0.0004346, 0.04135, 0.03947, 0.02119,
    0.0006481, 0.003358, 1.634e-06, 2.529e-06, 1.551e-06, 4.895e-05, 0.02007, 0.1024, 0.009934,
};

// Standardised shift of every joint's features, per (kind, faulty joint).
constexpr double kShift[][2 * kFeatureCount] = {
    {  // sensor_gain, joint 1, magnitude 0.005
        -54.2, 0.009406, -0.4315, -0.008068, -8.283, -0.2145, 0.1155, 0, 0.1904,
        -0.005984, -0.0161, -0.00118, 0.01286, -0.01161, -0.003526, -0.0287, 0, 0.03489,
    },
    {  // sensor_gain, joint 2, magnitude 0.005
        0, 0.02755, 0, 0, 0, 0, 0, 0, 0,
        -69.32, -0.007423, -0.3862, 0.06137, -23.72, -0.848, 0.01225, 0, 1.039,
    },
    {  // sensor_gain, joint 1, magnitude 0.008
        -86.71, -5.692e-05, -0.6866, -0.002779, -13.23, -0.3436, 0.1755, 0, 0.2862,
        0.004867, -0.007235, -0.007624, 0.006553, -0.003877, -0.004336, -0.02705, 0, 0.04916,
    },
    {  // sensor_gain, joint 2, magnitude 0.008
        0, 0.05352, 0, 0, 0, 0, 0, 0, 0,
        -110.9, -0.03013, -0.6156, 0.1086, -37.81, -1.377, 0.02938, 0, 1.678,
    },
    {  // sensor_gain, joint 1, magnitude 0.0125
        -135.5, -0.006531, -1.053, 0.01159, -20.55, -0.5072, 0.2753, 0, 0.4631,
        -0.008687, 0.002055, 0.0105, 0.005136, -0.003151, -0.0007495, -0.004931, 0, 0.08058,
    },
    {  // sensor_gain, joint 2, magnitude 0.0125
        0, 0.08502, 0, 0, 0, 0, 0, 0, 0,
        -173.3, -0.0551, -0.9758, 0.1886, -58.78, -2.17, 0.03271, 0, 2.621,
    },
    {  // sensor_offset, joint 1, magnitude 0.2
        -0.003929, 76.16, 0.0391, 0.06256, -0.0257, -0.03852, 0.02263, 0, 0.03439,
        -0.009823, 0.05782, 0.07853, -0.003906, -0.005146, 0.01333, -0.03777, 0, 0.6748,
    },
    {  // sensor_offset, joint 2, magnitude 0.2
        0, -0.02703, 0, 0, 0, 0, 0, 0, 0,
        -0.02648, 59.58, 0.0811, 0.008442, -0.006097, 0.01739, -0.03181, 0, 0.6781,
    },
    {  // sensor_offset, joint 1, magnitude 0.32
        0.01024, 121.9, 0.08743, 0.08954, -0.06122, -0.05916, 0.01992, 0.2534, 0.06079,
        -0.03131, 0.08182, 0.1367, 0.007764, -0.01074, 0.01304, -0.04826, 0, 1.101,
    },
    {  // sensor_offset, joint 2, magnitude 0.32
        0, -0.056, 0, 0, 0, 0, 0, 0, 0,
        -0.02784, 95.34, 0.1163, 0.002014, -0.001209, 0.01276, -0.0142, 0, 1.099,
    },
    {  // sensor_offset, joint 1, magnitude 0.5
        0.01647, 190.4, 0.09238, 0.1149, -0.07512, -0.06035, 0.03904, 1.267, 0.08303,
        -0.0596, 0.1265, 0.2203, 0.009535, -0.00629, 0.01133, -0.0463, 0, 1.725,
    },
    {  // sensor_offset, joint 2, magnitude 0.5
        0, -0.08257, 0, 0, 0, 0, 0, 0, 0,
        -0.06862, 149, 0.2027, 0.009699, -0.002616, 0.007398, -0.02716, 0, 1.725,
    },
    {  // sensor_noise, joint 1, magnitude 3
        -2.024, 1.003, 6.385, 5.338, -10.11, 4.015, 24.92, 0, 45.72,
        -0.00691, -0.8131, -0.006533, 0.005701, -0.005642, -0.008247, -0.01189, 0, -0.04198,
    },
    {  // sensor_noise, joint 2, magnitude 3
        0, 0.7304, 0, 0, 0, 0, 0, 0, 0,
        0.6902, -3.347, -3.728, 10.19, -5.54, 5.425, 19.83, 58.26, 37.28,
    },
    {  // sensor_noise, joint 1, magnitude 4.8
        3.69, -1.66, 2.41, 7.085, -25.51, 1.146, 36.53, 0, 68.01,
        -0.6953, 1.214, 0.694, -0.2736, -1.198, 0.0665, -0.8498, -0.3906, -0.03053,
    },
    {  // sensor_noise, joint 2, magnitude 4.8
        0, 1.013, 0, 0, 0, 0, 0, 0, 0,
        2.042, -5.571, -8.422, 20.3, -13.8, 16.55, 39.65, 0, 70.97,
    },
    {  // sensor_noise, joint 1, magnitude 7.5
        5.189, 16.62, -22.09, -6.016, -22.8, -16.76, 46.92, 0, 88.94,
        -0.6823, -12.98, 0.6796, -0.2588, -1.193, 0.06193, -0.8444, -0.3906, -0.05119,
    },
    {  // sensor_noise, joint 2, magnitude 7.5
        0, 0.229, 0, 0, 0, 0, 0, 0, 0,
        4.26, -3.071, -9.206, 17.29, -25.22, 22.62, 60.15, 0, 111.3,
    },
    {  // tendon_slack, joint 1, magnitude 0.3
        -0.004407, -0.004874, 0.02025, 0.002535, 0.005232, -0.01782, 0.01478, -0.2534, 36.9,
        -0.004366, 0.0002845, -0.002399, -0.003162, -0.009323, -0.002879, -0.009113, 0, -0.009125,
    },
    {  // tendon_slack, joint 2, magnitude 0.3
        0, 0.005244, 0, 0, 0, 0, 0, 0, 0,
        0.01432, -0.03813, -0.02555, 0.05096, -0.056, 0.04014, -0.01857, 0, 113.9,
    },
    {  // tendon_slack, joint 1, magnitude 0.48
        -0.007425, -0.0002264, 0.02047, 0.007404, 0.02311, -0.03566, 0.05311, -0.2534, 45.37,
        -0.004914, -0.0003866, 0.003998, -0.003144, -0.003243, 0.002561, -0.01952, 0, 0.00524,
    },
    {  // tendon_slack, joint 2, magnitude 0.48
        0, 0.1284, 0, 0, 0, 0, 0, 0, 0,
        -0.06133, -0.2196, 0.05602, 0.1456, -0.08179, 0.1855, -0.2548, 0.09764, 136.2,
    },
    {  // tendon_slack, joint 1, magnitude 0.75
        -0.01131, -0.005373, 0.04262, 0.02303, -0.01441, -0.07103, 0.01222, -0.5067, 62.57,
        -0.004878, 0.002757, -0.003747, -0.009227, -0.003177, -0.006517, -0.00853, 0, -0.003202,
    },
    {  // tendon_slack, joint 2, magnitude 0.75
        0, 0.04047, 0, 0, 0, 0, 0, 0, 0,
        0.1068, -0.04926, -0.1131, 0.1274, -0.04092, 0.04103, -0.2406, 0, 166.7,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.6
        1.218, 1.402, -4.383, -1.364, -9.011, 7.865, -0.7627, -0.5067, 11.65,
        -0.01033, -1.278, -0.0038, 0.008594, -0.01218, -0.0135, -0.003169, 0, -0.007855,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.6
        0, 0.3941, 0, 0, 0, 0, 0, 0, 0,
        -0.2752, -1.241, -1.158, -4.092, -3.738, 3.659, 3.322, 0.8788, -27.46,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        4.656, 2.331, -32.74, -5.348, -72.46, 51.4, 23.08, 56.75, 114.3,
        -0.005105, -1.531, 0.005762, -0.003921, -0.008394, 0.01335, -0.01832, 0, 0.01588,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, 698.3, 0, 0, 0, 0, 0, 0, 0,
        -29.04, 254.4, 2.92e+04, -69.8, -464.5, -104.6, 186.8, 81.28, 110.9,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        4.656, 2.331, -32.74, -5.348, -72.46, 51.4, 23.08, 56.75, 114.3,
        -0.005105, -1.531, 0.005762, -0.003921, -0.008394, 0.01335, -0.01832, 0, 0.01588,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, 698.3, 0, 0, 0, 0, 0, 0, 0,
        -29.04, 254.4, 2.92e+04, -69.8, -464.5, -104.6, 186.8, 81.28, 110.9,
    },
    {  // tendon_friction, joint 1, magnitude 0.3
        -0.07793, -0.2325, 0.01005, -0.2244, 586.7, 3.876, 0.3416, 0, 1.24,
        0.005657, 0.1934, -0.04294, 0.005222, 0.002323, -0.01365, -0.006099, 0, -0.2943,
    },
    {  // tendon_friction, joint 2, magnitude 0.3
        0, -0.04609, 0, 0, 0, 0, 0, 0, 0,
        -0.08339, 0.1265, 0.2913, -0.6999, 1553, 15.87, 1.836, 0, 4.552,
    },
    {  // tendon_friction, joint 1, magnitude 0.48
        -0.0987, -0.3822, 0.01823, -0.3161, 938.8, 6.155, 0.4591, 0, 2.007,
        0.0145, 0.3191, -0.06819, -0.006002, -0.001453, 0.006446, -0.002598, 0, -0.5015,
    },
    {  // tendon_friction, joint 2, magnitude 0.48
        0, 0.04197, 0, 0, 0, 0, 0, 0, 0,
        -0.2297, 0.03648, 0.5862, -1.025, 2484, 25.46, 2.686, 0, 7.42,
    },
    {  // tendon_friction, joint 1, magnitude 0.75
        -0.1036, -0.6172, -0.03407, -0.5647, 1467, 9.591, 0.7574, -0.2534, 3.254,
        0.03084, 0.5196, -0.1163, -0.005943, 0.008909, 0.009266, 0.02025, 0, -0.8326,
    },
    {  // tendon_friction, joint 2, magnitude 0.75
        0, 0.0118, 0, 0, 0, 0, 0, 0, 0,
        -0.3074, 0.1383, 0.8548, -1.649, 3882, 39.72, 4.295, 0, 11.82,
    },
    {  // motor_torque, joint 1, magnitude 0.05
        -0.02604, -0.07305, 5562, 45.11, 510.7, 2.317, 1.373, -0.7601, 3.38,
        -0.0004406, 0.05791, 0.002205, 0.01428, -0.004619, -0.0007639, -0.03174, 0, 0.1033,
    },
    {  // motor_torque, joint 2, magnitude 0.05
        0, -0.01634, 0, 0, 0, 0, 0, 0, 0,
        0.1996, 0.0914, 3807, 35.61, 1520, 10.14, 2.371, 0, 2.069,
    },
    {  // motor_torque, joint 1, magnitude 0.08
        -0.002811, -0.1186, 9190, 74.54, 844, 3.79, 2.113, -1.52, 5.848,
        -0.001932, 0.09701, 0.01885, 0.001639, -0.009142, 0.009906, -0.02248, 0, 0.1877,
    },
    {  // motor_torque, joint 2, magnitude 0.08
        0, -0.06425, 0, 0, 0, 0, 0, 0, 0,
        0.2268, 0.1488, 6289, 58.81, 2511, 16.76, 3.958, 0, 3.453,
    },
    {  // motor_torque, joint 1, magnitude 0.125
        0.1547, -0.2651, 1.51e+04, 122.6, 1387, 6.07, 3.316, -2.534, 10.04,
        -0.008279, 0.2265, 0.04108, -0.006303, -0.0123, 0.009878, -0.02884, 0, 0.3424,
    },
    {  // motor_torque, joint 2, magnitude 0.125
        0, -0.1023, 0, 0, 0, 0, 0, 0, 0,
        0.2898, 0.2285, 1.033e+04, 96.55, 4125, 27.54, 6.503, 0, 5.798,
    },
};

// Degrees of freedom of a unit's own spread about kSpread (1e+300: units do not differ
// measurably).
constexpr double kScaleDof[] = {
    1e+300, 720.9, 60.19, 48.04, 7.748, 80.29, 1e+300, 0.1028, 133.3,
    162.2, 1e+300, 1e+300, 371.7, 31.36, 1e+300, 68.56, 4.295, 33.41,
};

// Speed of the friction feature per joint, rad/s (coulomb + speed * viscous).
constexpr double kFrictionSpeed[] = {0.8349, 0.9912};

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
const MeasuredModel kMeasuredTwoLink{"two-link", 2, 760, "gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 20 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp", kSpread, kRows, kScaleDof, kFrictionSpeed};

}  // namespace gravitas::diagnostics
