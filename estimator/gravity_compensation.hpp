#pragma once
// Gravity compensation from a calibration: for any sensor reading, the torque each joint's drive
// must apply to hold the arm still against gravity (the use the paper puts its dynamic estimates
// to). The structure (axes, centre-of-mass directions) comes from the device description, the
// first moments, gains and offsets from the calibration result.
//
// Shaped f(model, data, args): the model is immutable, the data holds the scratch of one
// evaluation (fixed-capacity Eigen types: no heap), so it can run in a 1 kHz control loop.

#include "estimator/calibration_result.hpp"
#include "estimator/gravity_model.hpp"
#include "plant/device_description.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::estimator {

struct GravityCompensationModel {
  ChainModel chain;
  plant::JointVector gain_deg_per_v;  ///< 0 for a joint gravity cannot see (its angle is moot)
  plant::JointVector offset_deg;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxGravityTerms, 1> first_moment_kg_m;
};

/// Builds the model. Throws std::invalid_argument, naming the joint or term, unless the result
/// belongs to the device (same joint count), holds a gravity model whose terms match the
/// device's structure, and every joint is converged (or unobservable, whose angle gravity
/// ignores) with a finite gain and offset.
[[nodiscard]] GravityCompensationModel make_gravity_compensation(
    const plant::DeviceDescription& description, const CalibrationResult& result);

struct GravityCompensationData {
  ChainData chain;
  GravityRegressor regressor;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, plant::kMaxJoints, 1> theta_rad;
};

/// Holding torque of every joint, N m, towards +q (increasing sensor reading: the drive's
/// convention, as plant::MotorCommand), at the sensor readings `position_v` (V, one per joint).
/// Precondition: position_v.size() == the model's joint count and every reading finite.
void holding_torque(const GravityCompensationModel& model, GravityCompensationData& data,
                    const plant::JointVector& position_v, plant::JointVector& torque_n_m);

}  // namespace gravitas::estimator
