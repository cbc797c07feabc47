// clang-format off
// Measured on the simulated two-link (generated; do not edit) with:
//   gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 20 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp
// Re-measure after any change to the estimator, the plant or the device model.
// Features, in this order per joint: gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m, viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion.
// A 0 is a feature that did not vary or is not available (no scale to standardise by).
#include "diagnostics/measured_models.hpp"

namespace gravitas::diagnostics {
namespace {

// Pooled within-unit cycle-to-cycle standard deviation, per joint.
constexpr double kSpread[] = {
    0.0004211, 0.001533, 3.645e-06, 1.087e-05, 3.62e-05, 0.0002893, 0.02862, 0.04013, 0.01612,
    0.0004305, 0.002248, 1.04e-06, 2.376e-06, 1.781e-05, 4.842e-05, 0.01499, 0.2216, 0.0085,
};

// Standardised shift of every joint's features, per (kind, faulty joint).
constexpr double kShift[][2 * kFeatureCount] = {
    {  // sensor_gain, joint 1, magnitude 0.005
        -90.4, 0.1088, -0.7555, -0.229, 7.133, -0.09392, 0.1991, 0, 0.256,
        -0.003463, -0.07398, 0.011, -0.001656, -0.002333, -0.00324, 0.01449, 0, 0.09091,
    },
    {  // sensor_gain, joint 2, magnitude 0.005
        0, 0.0369, 0, 0, 0, 0, 0, 0, 0,
        -104.3, -0.07401, -0.6458, 0.1311, 0.9904, -0.93, 0.02023, 0.04512, 1.194,
    },
    {  // sensor_gain, joint 1, magnitude 0.008
        -144.6, 0.1095, -1.211, -0.2792, 11.68, -0.2512, 0.3105, 0, 0.398,
        -0.003256, -0.0781, 0.01379, 0.001275, -0.05726, 0.0008017, -0.002394, 0, 0.1305,
    },
    {  // sensor_gain, joint 2, magnitude 0.008
        0, 0.05646, 0, 0, 0, 0, 0, 0, 0,
        -166.9, -0.1078, -1.038, 0.2103, 1.648, -1.482, -0.004808, 0.1805, 1.908,
    },
    {  // sensor_gain, joint 1, magnitude 0.0125
        -226.1, 0.2822, -1.834, -0.4767, 18.77, -0.3913, 0.4414, 0, 0.6299,
        0.002964, -0.1976, 0.01604, 0.007609, -0.0403, -0.0005266, 0.001471, 0, 0.1958,
    },
    {  // sensor_gain, joint 2, magnitude 0.0125
        0, 0.08585, 0, 0, 0, 0, 0, 0, 0,
        -260.9, -0.1587, -1.62, 0.316, 2.552, -2.295, -0.01082, 0.1805, 3.008,
    },
    {  // sensor_offset, joint 1, magnitude 0.2
        -0.00356, 130.4, 0.1102, 0.0649, -3.08, -0.1009, -0.05381, -0.2492, 0.02013,
        -0.01811, -0.01334, 0.09691, 0.02055, -0.04569, -0.01311, -0.003286, 0, 0.794,
    },
    {  // sensor_offset, joint 2, magnitude 0.2
        0, 0.00132, 0, 0, 0, 0, 0, 0, 0,
        -0.01156, 88.95, 0.0935, 0.01936, -0.04639, -0.01716, -0.02097, 0, 0.7915,
    },
    {  // sensor_offset, joint 1, magnitude 0.32
        -0.008413, 208.7, 0.1776, 0.1017, -4.922, -0.1142, -0.02566, -0.2492, 0.03859,
        -0.02319, -0.02451, 0.1487, 0.03952, -0.006192, -0.02081, 0.005578, 0, 1.287,
    },
    {  // sensor_offset, joint 2, magnitude 0.32
        0, 0.005486, 0, 0, 0, 0, 0, 0, 0,
        -0.03027, 142.3, 0.1542, 0.04415, -0.02307, -0.02217, 0.001625, 0, 1.278,
    },
    {  // sensor_offset, joint 1, magnitude 0.5
        0.1041, 326, 0.1857, 0.1553, -7.723, -0.1082, -0.03318, -0.2492, 0.06966,
        -0.04506, -0.004398, 0.2425, 0.05749, -0.0258, -0.0265, -0.01697, 0, 1.986,
    },
    {  // sensor_offset, joint 2, magnitude 0.5
        0, 0.00895, 0, 0, 0, 0, 0, 0, 0,
        -0.04758, 222.4, 0.2385, 0.06371, -0.02353, -0.03458, -0.03009, 0, 1.986,
    },
    {  // sensor_noise, joint 1, magnitude 3
        0.6397, -2.043, 0.3466, -6.043, -2.316, -3.432, 34.69, 1.246, 63.94,
        -0.002766, 1.335, -0.004172, 0.002929, -0.0171, 0.004048, 0.01298, 0, -0.05505,
    },
    {  // sensor_noise, joint 2, magnitude 3
        0, 1.318, 0, 0, 0, 0, 0, 0, 0,
        1.134, -4.703, -3.969, 2.384, -2.21, -0.6635, 28.18, -2.211, 45.58,
    },
    {  // sensor_noise, joint 1, magnitude 4.8
        1.167, -1.096, -1.646, -14.39, -6.639, -7.727, 50.85, 32.89, 92.75,
        -9.713e-05, 0.644, -0.009604, -0.004594, -0.0477, -0.001206, 0.004108, 0.04512, -0.1024,
    },
    {  // sensor_noise, joint 2, magnitude 4.8
        0, 1.977, 0, 0, 0, 0, 0, 0, 0,
        3.075, -6.897, -7.143, 3.269, -5.631, -4.102, 51.15, -1.038, 85.39,
    },
    {  // sensor_noise, joint 1, magnitude 7.5
        3.652, 19.39, -22.3, -39.18, -17.49, -20.47, 66.02, 315, 120.3,
        -0.00514, -13.4, -0.007956, 0.008522, -0.02678, 0.007418, 0.002786, 0, -0.126,
    },
    {  // sensor_noise, joint 2, magnitude 7.5
        0, 1.347, 0, 0, 0, 0, 0, 0, 0,
        4.045, -4.359, -6.794, 0.2159, -13.25, -5.337, 78.07, 5.955, 132.1,
    },
    {  // tendon_slack, joint 1, magnitude 0.3
        0.06941, -0.01312, -0.09208, -0.02997, -0.03092, 0.04362, -0.003467, 0, 51.63,
        -0.003537, 0.006475, -0.001707, 0.004621, -0.007657, -0.009155, -0.005375, 0, -0.01166,
    },
    {  // tendon_slack, joint 2, magnitude 0.3
        0, 0.006039, 0, 0, 0, 0, 0, 0, 0,
        -0.01339, -0.02576, 0.005995, 0.004398, 0.00199, 0.007282, 0.01464, 0.04512, 136.5,
    },
    {  // tendon_slack, joint 1, magnitude 0.48
        0.06115, -0.01245, -0.08284, -0.03069, -0.03333, 0.02701, -0.01617, 0, 62.38,
        -0.004038, 0.003558, 0.0002806, 0.006241, -0.0193, -0.0139, -0.004336, 0, 0.01217,
    },
    {  // tendon_slack, joint 2, magnitude 0.48
        0, 0.00557, 0, 0, 0, 0, 0, 0, 0,
        -0.01475, -0.02404, 0.006358, -0.004792, -0.005866, -0.0004782, 0.005518, 0, 162.7,
    },
    {  // tendon_slack, joint 1, magnitude 0.75
        0.1046, -0.016, -0.1299, -0.06254, -0.02485, 0.07528, 0.02626, 0, 86.98,
        0.004092, 0.006601, -0.007161, 0.006447, -0.04304, -0.006794, 0.01423, 0, -0.005581,
    },
    {  // tendon_slack, joint 2, magnitude 0.75
        0, 0.007345, 0, 0, 0, 0, 0, 0, 0,
        -0.01052, -0.03036, -0.000299, 0.005421, 0.001128, 0.004985, 0.01619, 0.09023, 198.6,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.5
        0.8675, 3.997, -4.776, -3.495, 3.676, 10.19, 0.04776, 0.4984, -6.481,
        0.0006055, -2.737, -0.007776, 0.01453, -0.05257, -0.01854, 0.01014, 0, -0.02435,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.5
        0, -0.5399, 0, 0, 0, 0, 0, 0, 0,
        -0.2296, 2.034, 0.8913, -5.107, -0.2391, 5.593, 4.305, -0.04512, -2.882,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.8
        6.186, 7.411, -14.59, -13.27, 12.14, 45.67, 10.43, 1.246, 45.56,
        0.002786, -5.073, -0.01137, 0.005248, -0.0219, -0.008777, 0.01108, 0, -0.05997,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.8
        0, -2.055, 0, 0, 0, 0, 0, 0, 0,
        -0.2873, 7.838, 2.452, -19.18, -3.156, 26.66, 18.77, -1.85, -5.105,
    },
    {  // tendon_stiffness, joint 1, magnitude 0.9
        14.39, 9.848, -27.89, -27.69, 7.235, 93.01, 34.35, 2.99, 137.8,
        -0.004025, -6.743, 0.0118, 0.002931, -0.04194, 0.004197, -0.009014, 0, 0.08312,
    },
    {  // tendon_stiffness, joint 2, magnitude 0.9
        0, -284, 0, 0, 0, 0, 0, 0, 0,
        -4514, 4327, 6.57e+04, -182.6, -12.32, -19.2, 273, 31.58, 92.01,
    },
    {  // tendon_friction, joint 1, magnitude 0.3
        -0.005374, 0.2394, -0.1899, -0.3376, 93.01, 5.683, 0.3675, -0.2492, 0.5014,
        0.01135, -0.1703, -0.08427, -0.00285, -0.05769, 0.0111, 0.01541, 0.04512, -0.6686,
    },
    {  // tendon_friction, joint 2, magnitude 0.3
        0, -0.0827, 0, 0, 0, 0, 0, 0, 0,
        -0.1873, 0.2891, 0.3376, -0.9843, 101.9, 15.91, 2.63, 0, 4.621,
    },
    {  // tendon_friction, joint 1, magnitude 0.48
        0.01247, 0.4073, -0.353, -0.5477, 148.3, 9.176, 0.5658, -0.2492, 0.8512,
        0.01234, -0.2888, -0.1326, -0.000487, -0.04203, 0.01475, 0.01846, 0.04512, -1.089,
    },
    {  // tendon_friction, joint 2, magnitude 0.48
        0, -0.1374, 0, 0, 0, 0, 0, 0, 0,
        -0.2702, 0.486, 0.513, -1.572, 163.4, 25.47, 4.148, 0, 7.538,
    },
    {  // tendon_friction, joint 1, magnitude 0.75
        0.04295, 0.563, -0.5205, -0.768, 230.3, 14.34, 0.8968, 0, 1.448,
        0.01851, -0.3955, -0.2009, -0.0255, -0.02854, 0.03012, 0.05149, 0, -1.688,
    },
    {  // tendon_friction, joint 2, magnitude 0.75
        0, -0.2269, 0, 0, 0, 0, 0, 0, 0,
        -0.3591, 0.8084, 0.7652, -2.635, 255.8, 39.52, 6.283, -0.1805, 12.11,
    },
    {  // motor_torque, joint 1, magnitude 0.05
        -0.003295, 191.6, 8927, 72.88, 113.2, 4.081, 1.921, 0.2492, 3.467,
        0.004224, -130.7, 0.02915, 0.007297, -0.01828, -0.004686, -0.007614, 0, 0.2801,
    },
    {  // motor_torque, joint 2, magnitude 0.05
        0, -205.5, 0, 0, 0, 0, 0, 0, 0,
        0.003913, 140.2, 5980, 37.75, 107.2, 9.84, 3.456, -0.767, 1.835,
    },
    {  // motor_torque, joint 1, magnitude 0.08
        0.02143, 304.6, 1.475e+04, 120.6, 185.8, 6.624, 3.019, 0.4984, 5.756,
        -0.01382, -207.8, 0.05968, 0.01767, -0.003446, -0.01598, 0.0002664, 0, 0.4818,
    },
    {  // motor_torque, joint 2, magnitude 0.08
        0, -342, 0, 0, 0, 0, 0, 0, 0,
        -0.1227, 233.2, 9880, 62.37, 177.1, 16.16, 5.604, -1.354, 3.165,
    },
    {  // motor_torque, joint 1, magnitude 0.125
        0.06668, 471.6, 2.423e+04, 198.2, 307.8, 10.77, 4.777, 0.9967, 9.598,
        -0.01807, -321.7, 0.09991, 0.02342, -0.0574, -0.01765, -0.0003214, 0, 0.8572,
    },
    {  // motor_torque, joint 2, magnitude 0.125
        0, -568.6, 0, 0, 0, 0, 0, 0, 0,
        -0.1405, 387.7, 1.623e+04, 102.7, 290.5, 26.87, 9.071, -3.835, 5.503,
    },
};

// Degrees of freedom of a unit's own spread about kSpread (1e+300: units do not differ
// measurably).
constexpr double kScaleDof[] = {
    1e+300, 170.7, 109.5, 59.18, 15.71, 1e+300, 36.41, 4.864, 1e+300,
    7.656, 34.78, 9.42, 6.633, 19.52, 5.109, 3508, 4.522, 15.73,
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
const MeasuredModel kMeasuredTwoLink{"two-link", 2, 760, "gravitas-harness signatures --device two-link --units 40 --cycles-per-unit 20 --fault-units 10 --multiples 1,1.6,2.5 --jobs 2 --output diagnostics/measured_two_link.cpp", kSpread, kRows, kScaleDof};

}  // namespace gravitas::diagnostics
