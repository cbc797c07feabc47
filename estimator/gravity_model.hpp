#pragma once
// Gravity of a serial chain of revolute joints from its known structure (CAD placements, centre
// of mass directions, gravity vector) and unknown first moments. Everything distal to joint i,
// with the distal joints at zero, has first moment v_i (kg m) about joint i:
//   v_i = mu_i d_i + M_{>i} o_{i+1},
// d_i the CAD direction of link i's centre of mass, o_{i+1} the origin of the next joint in frame
// i. The holding torque of joint j towards +theta_j is
//   tau_j = z_j . (g x sum_{i >= j} R_i v_i),
// linear in the scalars (mu_i, M_{>i}): their regressor is what the offset fit and the gravity
// compensation use. Only gravity's direction relative to the axes matters, which is why a joint
// whose axis stays parallel to gravity, or whose distal mass lies on its axis, is unobservable.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <numbers>
#include <string>

#include "plant/device_description.hpp"

namespace gravitas::estimator {

inline constexpr int kMaxGravityTerms = 2 * plant::kMaxJoints;

/// Sensor gains and offsets are in degrees (theta = alpha q + beta), the chain's angles in radians.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct ChainModel {
  int joints = 0;
  std::array<Eigen::Matrix3d, plant::kMaxJoints> rotation{};  ///< parent-from-joint at theta = 0
  Eigen::Vector3d gravity_m_per_s2 = Eigen::Vector3d::Zero();
  int terms = 0;
  std::array<int, kMaxGravityTerms> term_joint{};                  ///< 0-based joint of each term
  std::array<Eigen::Vector3d, kMaxGravityTerms> term_direction{};  ///< unit, in that joint's frame
  /// Placements whose rotation is a signed permutation (entries 0 and +-1 only, as the devices'
  /// right-angle placements are): forward_kinematics() moves r's columns instead of multiplying
  /// by it, r R's column c being permutation_sign[c] times r's column permutation_column[c]
  /// (the same numbers). make_chain_model() sets them; left false, the product is formed.
  std::array<bool, plant::kMaxJoints> placement_permutation{};
  std::array<std::array<int, 3>, plant::kMaxJoints> permutation_column{};
  std::array<std::array<double, 3>, plant::kMaxJoints> permutation_sign{};
};

/// Builds the chain and its gravity terms (a child origin parallel to the centre of mass
/// direction adds no new term). Throws std::invalid_argument on a zero com_direction or a
/// non-finite gravity vector.
[[nodiscard]] ChainModel make_chain_model(const plant::DeviceDescription& description);

/// Scratch for one evaluation: frames at a configuration.
struct ChainData {
  std::array<Eigen::Matrix3d, plant::kMaxJoints> frame{};  ///< base-from-joint rotation
  std::array<Eigen::Vector3d, plant::kMaxJoints> axis{};   ///< joint axis in the base frame
  /// The last angle of each joint forward_kinematics() took the cosine and sine of, and those:
  /// angles from ADC readings repeat from one period to the next, and the library call is most
  /// of a two-joint evaluation. NaN: none yet.
  std::array<double, plant::kMaxJoints> trig_theta_rad = [] {
    std::array<double, plant::kMaxJoints> none{};
    none.fill(std::numeric_limits<double>::quiet_NaN());
    return none;
  }();
  std::array<double, plant::kMaxJoints> cos_theta{};
  std::array<double, plant::kMaxJoints> sin_theta{};
};

using GravityRegressor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                       plant::kMaxJoints, kMaxGravityTerms>;

/// Frames at joint angles theta_rad.
void forward_kinematics(const ChainModel& model, ChainData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& theta_rad);

/// Holding torques towards +theta per unit first moment: joints x terms (after forward_kinematics).
void gravity_regressor(const ChainModel& model, const ChainData& data, GravityRegressor& out);

/// d(regressor)/d(theta_k): joints x terms.
void gravity_regressor_derivative(const ChainModel& model, const ChainData& data, int k,
                                  GravityRegressor& out);

/// Why a joint is unobservable from gravity whatever the pose, or empty if some pose excites it.
/// Checks a fixed spread of configurations of every joint.
[[nodiscard]] std::string structural_unobservability(const ChainModel& model, int joint);

}  // namespace gravitas::estimator
