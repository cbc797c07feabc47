// The plant's rigid-body dynamics against MuJoCo, an independent implementation: the same chain
// (joint placements, hinge axes, masses, centres of mass, inertia tensors, gravity) written as
// MJCF from the loaded device, compared on seeded random states inside the joint limits. Both
// of the plant's paths are checked: the reference of rigid_body_dynamics.hpp (RNEA, link-Jacobian
// mass matrix, Cholesky solve) and the simulator's chain_kernel.hpp.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "mujoco_model.hpp"
#include "plant/chain_kernel.hpp"
#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace gravitas::plant {
namespace {

constexpr double kTolerance = 1e-9;  ///< relative to each quantity's largest entry
constexpr int kStates = 500;

/// Worst relative differences, plant against MuJoCo, over a set of states.
struct Differences {
  double acceleration = 0.0;         ///< reference path: M^-1 (tau - C qd - G)
  double kernel_acceleration = 0.0;  ///< the simulator's kernel
  double mass_matrix = 0.0;
  double bias = 0.0;  ///< C qd + G
  double gravity = 0.0;
  std::string worst_state;  ///< where the acceleration differed most
};

double relative(const Eigen::Ref<const Eigen::MatrixXd>& plant,
                const Eigen::Ref<const Eigen::MatrixXd>& mujoco) {
  return (plant - mujoco).cwiseAbs().maxCoeff() / std::max(plant.cwiseAbs().maxCoeff(), 1e-300);
}

/// Where the random states are drawn: per joint an angle range and a torque magnitude.
struct StateRanges {
  std::vector<std::pair<double, double>> angle_rad;
  std::vector<double> torque_n_m;
};

/// A device's joint-angle ranges (its limits in sensor volts through its true sensor law) and
/// the drive's current-limited torques.
StateRanges device_ranges(const DeviceModel& m) {
  StateRanges out;
  for (int j = 0; j < m.description.joint_count(); ++j) {
    out.angle_rad.push_back(test::joint_range_rad(m, j));
    out.torque_n_m.push_back(max_joint_torque_n_m(m.description, j));
  }
  return out;
}

/// The plant's `chain` against MuJoCo's model of `mujoco_chain` (the same chain unless a test
/// perturbs it) on `kStates` random states drawn from `seed`: angles and torques uniform within
/// `ranges`, velocities up to 10 rad/s.
Differences compare(const StateRanges& ranges, const ChainModel& chain,
                    const ChainModel& mujoco_chain, std::uint64_t seed) {
  const test::MjModelPtr model = test::compile_mjcf(test::chain_mjcf(mujoco_chain, {}));
  const test::MjDataPtr data(mj_makeData(model.get()));
  const int n = chain.joint_count;
  EXPECT_EQ(model->nq, n);
  EXPECT_EQ(model->nv, n);
  // Nothing but the rigid bodies and gravity may act: no armature, damping, friction loss,
  // joint springs, limits or contacts on MuJoCo's side.
  for (int dof = 0; dof < model->nv; ++dof) {
    EXPECT_EQ(model->dof_armature[dof], 0.0);
    EXPECT_EQ(model->dof_damping[dof], 0.0);
    EXPECT_EQ(model->dof_frictionloss[dof], 0.0);
    EXPECT_EQ(model->jnt_stiffness[dof], 0.0);
    EXPECT_EQ(model->jnt_limited[dof], 0);
  }
  EXPECT_EQ(model->ngeom, 0);
  EXPECT_NE(model->opt.disableflags & mjDSBL_CONTACT, 0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(model->opt.gravity[a], mujoco_chain.gravity_m_per_s2(a));
  }
  const ChainKernel kernel = make_chain_kernel(chain);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Differences worst;
  std::vector<double> full(static_cast<std::size_t>(n * n));
  for (int state = 0; state < kStates; ++state) {
    JointVector q(n), qd(n), tau(n);
    for (int j = 0; j < n; ++j) {
      const auto [lo, hi] = ranges.angle_rad[static_cast<std::size_t>(j)];
      q(j) = lo + (hi - lo) * unit(rng);
      qd(j) = 10.0 * (2.0 * unit(rng) - 1.0);
      tau(j) = ranges.torque_n_m[static_cast<std::size_t>(j)] * (2.0 * unit(rng) - 1.0);
    }
    ChainData cd;
    forward_kinematics(chain, cd, q);
    JointVector bias, gravity;
    inverse_dynamics(chain, cd, qd, JointVector::Zero(n), 1.0, bias);
    inverse_dynamics(chain, cd, JointVector::Zero(n), JointVector::Zero(n), 1.0, gravity);
    JointMatrix m;
    mass_matrix(chain, cd, m);
    const JointVector qdd = m.llt().solve(tau - bias);
    JointVector qdd_kernel;
    forward_dynamics(kernel, q, qd, tau, {}, qdd_kernel);

    for (int j = 0; j < n; ++j) {
      data->qpos[j] = q(j);
      data->qvel[j] = qd(j);
      data->qfrc_applied[j] = tau(j);
    }
    mj_forward(model.get(), data.get());
    const Eigen::Map<const Eigen::VectorXd> mj_qacc(data->qacc, n);
    const Eigen::Map<const Eigen::VectorXd> mj_bias(data->qfrc_bias, n);
    const double acc = relative(qdd, mj_qacc);
    if (acc > worst.acceleration) {
      std::ostringstream s;
      s << "state " << state << "\n  theta " << q.transpose() << "\n  theta_dot " << qd.transpose()
        << "\n  tau " << tau.transpose() << "\n  plant  " << qdd.transpose() << "\n  mujoco "
        << mj_qacc.transpose();
      worst.worst_state = s.str();
    }
    worst.acceleration = std::max(worst.acceleration, acc);
    worst.kernel_acceleration = std::max(worst.kernel_acceleration, relative(qdd_kernel, mj_qacc));
    worst.bias = std::max(worst.bias, relative(bias, mj_bias));
    mj_fullM(model.get(), full.data(), data->qM);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        mj_mass(full.data(), n, n);
    worst.mass_matrix = std::max(worst.mass_matrix, relative(m, mj_mass));

    for (int j = 0; j < n; ++j) data->qvel[j] = 0.0;
    mj_forward(model.get(), data.get());
    worst.gravity = std::max(
        worst.gravity, relative(gravity, Eigen::Map<const Eigen::VectorXd>(data->qfrc_bias, n)));
  }
  return worst;
}

class MujocoRigidBody : public ::testing::TestWithParam<const char*> {};

TEST_P(MujocoRigidBody, AccelerationsMassMatrixAndGravityMatch) {
  const DeviceModel device = load_device(GetParam());
  const ChainModel chain = test::chain_of(device);
  const std::uint64_t seed = 20261221;
  SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(kStates) + " states");
  const Differences d = compare(device_ranges(device), chain, chain, seed);
  std::cout << GetParam() << ": worst relative differences against MuJoCo over " << kStates
            << " states: acceleration " << d.acceleration << " (kernel " << d.kernel_acceleration
            << "), mass matrix " << d.mass_matrix << ", C qd + G " << d.bias << ", G " << d.gravity
            << "\n";
  EXPECT_LT(d.acceleration, kTolerance) << d.worst_state;
  EXPECT_LT(d.kernel_acceleration, kTolerance);
  EXPECT_LT(d.mass_matrix, kTolerance);
  EXPECT_LT(d.bias, kTolerance);
  EXPECT_LT(d.gravity, kTolerance);
}

// The comparison is sharp enough to see a part-per-million error in any inertial or kinematic
// parameter: each perturbation of the MuJoCo side must push the accelerations beyond the
// tolerance.
TEST_P(MujocoRigidBody, DetectsPartPerMillionPerturbations) {
  const DeviceModel device = load_device(GetParam());
  const ChainModel chain = test::chain_of(device);
  const int last = chain.joint_count - 1;
  const auto l = static_cast<std::size_t>(last);
  struct Perturbation {
    std::string name;
    void (*apply)(ChainModel&, std::size_t);
  };
  const std::vector<Perturbation> perturbations = {
      {"mass of the last link", [](ChainModel& c, std::size_t i) { c.mass_kg[i] *= 1.0 + 1e-6; }},
      {"centre of mass of the last link",
       [](ChainModel& c, std::size_t i) { c.com_m[i].x() += 1e-6 * c.com_m[i].norm(); }},
      {"inertia of the first link",
       [](ChainModel& c, std::size_t) { c.inertia_kg_m2[0] *= 1.0 + 1e-6; }},
      {"origin of the last joint",
       [](ChainModel& c, std::size_t i) {
         c.origin_m[i].y() += 1e-6 * (0.01 + c.origin_m[i].norm());
       }},
      {"placement rotation of the last joint",
       [](ChainModel& c, std::size_t i) {
         c.rotation[i] =
             c.rotation[i] * Eigen::AngleAxisd(1e-6, Eigen::Vector3d::Ones().normalized());
       }},
      {"gravity", [](ChainModel& c, std::size_t) { c.gravity_m_per_s2 *= 1.0 + 1e-6; }},
  };
  for (const Perturbation& p : perturbations) {
    SCOPED_TRACE(p.name);
    ChainModel perturbed = chain;
    p.apply(perturbed, l);
    const Differences d = compare(device_ranges(device), chain, perturbed, 7);
    EXPECT_GT(d.acceleration, 10.0 * kTolerance);
  }
}

// General placements, offsets along every axis and full inertia tensors, which the devices
// (right-angle placements, principal axes along the joint frame) do not exercise.
TEST(MujocoRigidBody, MatchesOnRandomChains) {
  const std::uint64_t seed = 20261222;
  std::mt19937_64 rng(seed);
  double worst_acceleration = 0.0;
  for (const bool planar : {false, true}) {
    for (int n = 1; n <= kMaxJoints; ++n) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + (planar ? "planar" : "spatial") +
                   " chain of " + std::to_string(n));
      const ChainModel c = test::random_chain(n, planar, rng);
      StateRanges ranges;
      for (int j = 0; j < n; ++j) {
        ranges.angle_rad.emplace_back(-std::numbers::pi, std::numbers::pi);
        ranges.torque_n_m.push_back(1.0);
      }
      const Differences d = compare(ranges, c, c, rng());
      worst_acceleration = std::max(worst_acceleration, d.acceleration);
      EXPECT_LT(d.acceleration, kTolerance) << d.worst_state;
      EXPECT_LT(d.kernel_acceleration, kTolerance);
      EXPECT_LT(d.mass_matrix, kTolerance);
      EXPECT_LT(d.bias, kTolerance);
      EXPECT_LT(d.gravity, kTolerance);
    }
  }
  std::cout << "random chains: worst relative acceleration difference against MuJoCo "
            << worst_acceleration << "\n";
}

INSTANTIATE_TEST_SUITE_P(Devices, MujocoRigidBody, ::testing::Values("two-link", "six-dof"));

}  // namespace
}  // namespace gravitas::plant
