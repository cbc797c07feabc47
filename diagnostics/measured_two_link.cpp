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
    0.0008073, 0.002699, 8.218e-06, 3.576e-05, 2.016e-05, 0.001148, 0.04737, 0.1344, 0.02152,
    0.0005434, 0.003317, 1.229e-06, 3.487e-06, 2.652e-06, 0.0001199, 0.04649, 0.2152, 0.01157,
};

// Standardised shift of every joint's features, per (kind, faulty joint).
constexpr double kShift[][2 * kFeatureCount] = {
    {  // sensor_gain, joint 1, magnitude 0.005
        -47.1, -0.02104, -0.4127, -0.01183, -1.776, -0.04903, 0.1085, 0, 0.2233,
        0.005828, 0.02292, 0.002195, 0.001133, -0.009201, -0.006878, -0.01221, 0, 0.03258,
    },
    {  // sensor_gain, joint 2, magnitude 0.005
        0, 0.01681, 0, 0, 0, 0, 0, 0, 0,
        -82.64, -0.01337, -0.7095, 0.0485, -7.318, -0.1741, 0.06582, 0, 0.8305,
    },
    {  // sensor_gain, joint 1, magnitude 0.008
        -75.39, 0.01051, -0.6516, -0.03031, -2.883, -0.06979, 0.1609, 0, 0.3622,
        -0.01086, -0.003437, 0.01204, -0.005094, -0.01678, -0.008634, -0.004849, 0, 0.05177,
    },
    {  // sensor_gain, joint 2, magnitude 0.008
        0, 0.01936, 0, 0, 0, 0, 0, 0, 0,
        -132.2, -0.01643, -1.117, 0.06142, -11.68, -0.2627, 0.1701, 0, 1.334,
    },
    {  // sensor_gain, joint 1, magnitude 0.0125
        -117.8, 0.03853, -0.9946, -0.03389, -4.532, -0.08054, 0.2644, 0, 0.5564,
        -0.005106, -0.02378, 0.01227, -0.002054, -0.01338, -0.01337, -0.003985, 0, 0.07917,
    },
    {  // sensor_gain, joint 2, magnitude 0.0125
        0, 0.04045, 0, 0, 0, 0, 0, 0, 0,
        -206.6, -0.02835, -1.764, 0.07626, -18.17, -0.4307, 0.2743, 0, 2.106,
    },
    {  // sensor_offset, joint 1, magnitude 0.2
        0.02229, 74.04, 0.08713, -0.003314, 0.02165, -0.03863, 0.01249, 0, 0.01632,
        -0.01152, 0.05731, 0.06104, 0.0172, 0.02163, -0.004978, -0.001064, 0.04646, 0.5663,
    },
    {  // sensor_offset, joint 2, magnitude 0.2
        0, 0.0002419, 0, 0, 0, 0, 0, 0, 0,
        -0.005301, 60.29, 0.03556, 0.03464, 0.02947, 0.003444, -0.004508, 0.04646, 0.5659,
    },
    {  // sensor_offset, joint 1, magnitude 0.32
        0.07882, 118.4, 0.1418, 0.04612, -0.004783, -0.07244, 0.0005585, -0.2975, 0.02043,
        -0.0002331, 0.1139, 0.08444, 0.04097, 0.02908, 0.01039, -0.02771, 0.04646, 0.9145,
    },
    {  // sensor_offset, joint 2, magnitude 0.32
        0, -0.00552, 0, 0, 0, 0, 0, 0, 0,
        0.01162, 96.48, 0.05814, 0.0003786, 0.02691, 0.00795, -0.0001303, 0.04646, 0.9091,
    },
    {  // sensor_offset, joint 1, magnitude 0.5
        0.117, 185, 0.2213, 0.07834, -0.06836, -0.09386, -0.03962, 1.116, 0.01486,
        -0.0211, 0.1915, 0.1545, 0.0345, 0.03615, 0.002747, 0.005877, 0.04646, 1.419,
    },
    {  // sensor_offset, joint 2, magnitude 0.5
        0, -0.02933, 0, 0, 0, 0, 0, 0, 0,
        -0.002251, 150.8, 0.1172, -0.01931, 0.04549, 0.01123, 0.02369, 0.04646, 1.41,
    },
    {  // sensor_noise, joint 1, magnitude 3
        -2.663, 5.363, 0.2268, -3.978, -1.368, -0.01602, 23.05, 0, 45.14,
        -0.001197, -4.434, -1.228e-05, 0.008584, -0.02062, -0.01777, -0.0114, 0, -0.01682,
    },
    {  // sensor_noise, joint 2, magnitude 3
        0, -0.1959, 0, 0, 0, 0, 0, 0, 0,
        -1.629, 1.622, 1.263, -2.417, 1.009, 0.3956, 22.91, 18.97, 32.91,
    },
    {  // sensor_noise, joint 1, magnitude 4.8
        -3.803, 12.04, -1.965, -6.585, -0.94, -5.092, 32.83, 0, 65.84,
        0.5207, -10.24, -0.4959, -0.09045, -0.5156, -0.3243, 0.5135, 0.4182, -0.07311,
    },
    {  // sensor_noise, joint 2, magnitude 4.8
        0, -0.5601, 0, 0, 0, 0, 0, 0, 0,
        -4.025, 4.356, 3.517, -7.188, 0.8315, 0.2672, 32.97, 0, 62.16,
    },
    {  // sensor_noise, joint 1, magnitude 7.5
        -7.209, 25.99, -6.507, -11.25, -1.079, -7.045, 42.17, 0, 86.4,
        0.5524, -21.57, -0.5173, -0.08622, -0.5122, -0.3267, 0.5157, 0.4182, -0.08456,
    },
    {  // sensor_noise, joint 2, magnitude 7.5
        0, -1.668, 0, 0, 0, 0, 0, 0, 0,
        -4.982, 9.839, 8.853, -19.1, -6.858, -0.3548, 42.56, 0, 96.65,
    },
    {  // tendon_slack, joint 1, magnitude 0.3
        -0.002586, -0.01836, 0.07103, 0.04595, 0.006493, -0.03795, 0.006189, -0.1488, 35.7,
        0.003927, 0.01348, -0.002008, 0.004727, -0.005892, -0.01577, -0.008093, 0, 0.003406,
    },
    {  // tendon_slack, joint 2, magnitude 0.3
        0, 0.01805, 0, 0, 0, 0, 0, 0, 0,
        0.03191, -0.09976, -0.07716, 0.1305, 0.03413, 0.175, -0.02571, 0.09293, 99.99,
    },
    {  // tendon_slack, joint 1, magnitude 0.48
        -0.02138, -0.01943, 0.09991, 0.02478, 0.009485, -0.04789, -0.03101, -0.1488, 43.45,
        -0.01141, 0.02042, 0.01657, -0.01356, -0.01073, -0.004392, 0.01632, 0, 0.00565,
    },
    {  // tendon_slack, joint 2, magnitude 0.48
        0, 0.02763, 0, 0, 0, 0, 0, 0, 0,
        0.02668, -0.1347, -0.1284, 0.1989, 0.0417, 0.1612, 0.002235, 0.1859, 119.3,
    },
    {  // tendon_slack, joint 1, magnitude 0.75
        -0.01058, -0.03654, 0.1233, 0.07367, -0.03082, -0.0716, -0.001513, -0.1488, 62.01,
        0.001751, 0.02791, 0.0001238, 0.006057, -0.01063, 0.001543, -0.01517, 0, -0.005332,
    },
    {  // tendon_slack, joint 2, magnitude 0.75
        0, 0.02678, 0, 0, 0, 0, 0, 0, 0,
        0.1197, -0.1726, -0.1727, 0.1411, 0.0275, 0.1279, -0.04558, 0.1394, 144.2,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.6
        0.3824, 2.337, -4.08, 0.8207, -3.718, 9.865, 1.18, 0.3719, 12.04,
        -0.002655, -1.916, 0.009434, -0.006197, -0.002537, -0.0137, -0.01194, 0, -0.003708,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.6
        0, 0.08567, 0, 0, 0, 0, 0, 0, 0,
        -0.4453, -0.1378, -0.8651, -0.2117, -0.5502, 0.7071, 0.6962, 2.044, -22.7,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        1.232, 10.54, -30.27, 1.323, -21.26, 66.51, 14.41, 14.5, 110.9,
        0.006242, -8.553, 0.005586, -0.0008706, -0.01011, 0.006408, 0.001243, 0, 0.02838,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, 926.1, 0, 0, 0, 0, 0, 0, 0,
        -6362, 1420, 2.843e+05, -169.9, -6546, -50.82, 124.5, 43.83, 183.4,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        1.232, 10.54, -30.27, 1.323, -21.26, 66.51, 14.41, 14.5, 110.9,
        0.006242, -8.553, 0.005586, -0.0008706, -0.01011, 0.006408, 0.001243, 0, 0.02838,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, 926.1, 0, 0, 0, 0, 0, 0, 0,
        -6362, 1420, 2.843e+05, -169.9, -6546, -50.82, 124.5, 43.83, 183.4,
    },
    {  // tendon_friction, joint 1, magnitude 0.3
        0.01681, -0.05653, -0.07314, -0.08213, 224.5, 1.113, -0.02314, 0, 0.9451,
        -0.0007235, 0.05085, -0.02023, -0.01125, 0.01203, 0.006994, -0.01563, 0, -0.2448,
    },
    {  // tendon_friction, joint 2, magnitude 0.3
        0, -0.01265, 0, 0, 0, 0, 0, 0, 0,
        -0.06855, 0.0616, 0.09702, -0.1947, 935.6, 5.092, 0.08904, 0.04646, 3.786,
    },
    {  // tendon_friction, joint 1, magnitude 0.48
        0.03285, -0.09259, -0.1023, -0.1046, 359.1, 1.746, -0.0384, -0.1488, 1.555,
        0.01075, 0.08144, -0.042, -0.01131, 0.02228, 0.01673, -0.01925, 0, -0.4059,
    },
    {  // tendon_friction, joint 2, magnitude 0.48
        0, -0.02571, 0, 0, 0, 0, 0, 0, 0,
        -0.1298, 0.0906, 0.152, -0.2955, 1497, 8.129, 0.07083, 0.04646, 6.166,
    },
    {  // tendon_friction, joint 1, magnitude 0.75
        0.01882, -0.1246, -0.1533, -0.16, 561.2, 2.724, -0.01261, -0.2232, 2.518,
        0.006228, 0.1067, -0.06778, -0.01733, -0.01853, 0.01939, -0.01563, 0, -0.6877,
    },
    {  // tendon_friction, joint 2, magnitude 0.75
        0, -0.04779, 0, 0, 0, 0, 0, 0, 0,
        -0.2348, 0.1499, 0.2639, -0.4847, 2339, 12.65, 0.1008, 0.04646, 9.916,
    },
    {  // motor_torque, joint 1, magnitude 0.05
        0.04313, 0.05423, 3959, 22.36, 191.7, 0.5005, 1.103, 0.4463, 3.302,
        0.008697, -0.02252, 0.005573, -0.001958, 0.0005601, -0.0008564, -0.02145, 0, 0.09136,
    },
    {  // motor_torque, joint 2, magnitude 0.05
        0, -0.05159, 0, 0, 0, 0, 0, 0, 0,
        0.03475, 0.1014, 5063, 26.06, 895.2, 2.398, 1.121, 0, 1.459,
    },
    {  // motor_torque, joint 1, magnitude 0.08
        0.01639, 0.09414, 6540, 36.99, 316.7, 0.839, 1.785, 0.5951, 5.47,
        -0.006394, -0.05178, 0.02349, -0.005452, 0.0005567, -0.003731, -0.0004266, 0, 0.1599,
    },
    {  // motor_torque, joint 2, magnitude 0.08
        0, -0.0707, 0, 0, 0, 0, 0, 0, 0,
        0.06637, 0.1426, 8364, 43.02, 1479, 3.939, 1.769, 0, 2.441,
    },
    {  // motor_torque, joint 1, magnitude 0.125
        0.02132, 0.1385, 1.074e+04, 60.8, 520.2, 1.397, 2.875, 0.8182, 8.901,
        0.002902, -0.09152, 0.01151, 0.02489, 0.02029, -0.02196, -0.01597, 0, 0.2744,
    },
    {  // motor_torque, joint 2, magnitude 0.125
        0, -0.1417, 0, 0, 0, 0, 0, 0, 0,
        0.1542, 0.2777, 1.374e+04, 70.68, 2430, 6.444, 2.869, 0, 4.134,
    },
};

// Degrees of freedom of a unit's own spread about kSpread (1e+300: units do not differ
// measurably).
constexpr double kScaleDof[] = {
    46.54, 51.17, 192, 1e+300, 3.637, 1e+300, 53.53, 2.897, 1e+300,
    1e+300, 1e+300, 33.7, 1e+300, 2.185, 52.6, 542.1, 1.317, 16.96,
};

// Speed of the friction feature per joint, rad/s (coulomb + speed * viscous).
constexpr double kFrictionSpeed[] = {0.961, 1.145};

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
