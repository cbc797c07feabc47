// The dynamics algorithm against independent computations: Lagrange's equations built from
// forward kinematics alone (energy by finite differences), and the two-link closed form.
#include "plant/rigid_body_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "test_support.hpp"

namespace gravitas::plant {
namespace {

// Kinetic energy from forward kinematics only: link velocities by central differences of the
// poses along theta_dot (exact for the quadratic form up to O(eps^2)).
double kinetic_energy_from_poses(const ChainModel& c, const JointVector& theta,
                                 const JointVector& theta_dot) {
  const double eps = 1e-6;
  ChainData plus, minus, here;
  forward_kinematics(c, plus, theta + eps * theta_dot);
  forward_kinematics(c, minus, theta - eps * theta_dot);
  forward_kinematics(c, here, theta);
  double t = 0.0;
  for (int k = 0; k < c.joint_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const Eigen::Vector3d v = (plus.world_com_m[i] - minus.world_com_m[i]) / (2 * eps);
    const Eigen::Matrix3d r_dot = (plus.world_rotation[i] - minus.world_rotation[i]) / (2 * eps);
    const Eigen::Matrix3d w_hat = r_dot * here.world_rotation[i].transpose();
    const Eigen::Vector3d w(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
    const Eigen::Matrix3d inertia =
        here.world_rotation[i] * c.inertia_kg_m2[i] * here.world_rotation[i].transpose();
    t += 0.5 * c.mass_kg[i] * v.squaredNorm() + 0.5 * w.dot(inertia * w);
  }
  return t;
}

JointMatrix mass_from_energy(const ChainModel& c, const JointVector& theta) {
  const int n = c.joint_count;
  JointMatrix m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const JointVector ei = JointVector::Unit(n, i);
      const JointVector ej = JointVector::Unit(n, j);
      // Polarisation of the quadratic form T = 1/2 qd' M qd.
      m(i, j) = kinetic_energy_from_poses(c, theta, ei + ej) -
                kinetic_energy_from_poses(c, theta, ei) - kinetic_energy_from_poses(c, theta, ej);
    }
  }
  return m;
}

double potential_from_poses(const ChainModel& c, const JointVector& theta) {
  ChainData d;
  forward_kinematics(c, d, theta);
  double v = 0.0;
  for (int k = 0; k < c.joint_count; ++k) {
    v -= c.mass_kg[static_cast<std::size_t>(k)] *
         c.gravity_m_per_s2.dot(d.world_com_m[static_cast<std::size_t>(k)]);
  }
  return v;
}

// tau = M qdd + c(q, qd) + G from Lagrange: Christoffel symbols of M by central differences.
JointVector lagrange_torque(const ChainModel& c, const JointVector& q, const JointVector& qd,
                            const JointVector& qdd) {
  const int n = c.joint_count;
  const double h = 1e-4;
  std::array<JointMatrix, kMaxJoints> dm{};
  for (int k = 0; k < n; ++k) {
    const JointVector e = JointVector::Unit(n, k) * h;
    dm[static_cast<std::size_t>(k)] =
        (mass_from_energy(c, q + e) - mass_from_energy(c, q - e)) / (2 * h);
  }
  JointVector tau = mass_from_energy(c, q) * qdd;
  for (int i = 0; i < n; ++i) {
    double ci = 0.0;
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const double gamma =
            0.5 * (dm[static_cast<std::size_t>(k)](i, j) + dm[static_cast<std::size_t>(j)](i, k) -
                   dm[static_cast<std::size_t>(i)](j, k));
        ci += gamma * qd(j) * qd(k);
      }
    }
    const JointVector e = JointVector::Unit(n, i) * h;
    const double gi = (potential_from_poses(c, q + e) - potential_from_poses(c, q - e)) / (2 * h);
    tau(i) += ci + gi;
  }
  return tau;
}

class DynamicsAgainstLagrange : public ::testing::TestWithParam<const char*> {};

TEST_P(DynamicsAgainstLagrange, RneaAndMassMatrixMatchEnergyDerivatives) {
  const ChainModel c = test::chain_of(load_device(GetParam()));
  const int n = c.joint_count;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(-2.0, 2.0);
    JointVector q(n), qd(n), qdd(n);
    for (int j = 0; j < n; ++j) {
      q(j) = angle(rng);
      qd(j) = 2.0 * angle(rng);
      qdd(j) = 5.0 * angle(rng);
    }
    ChainData d;
    forward_kinematics(c, d, q);
    JointVector tau;
    inverse_dynamics(c, d, qd, qdd, 1.0, tau);
    const JointVector expected = lagrange_torque(c, q, qd, qdd);
    const double scale = expected.cwiseAbs().maxCoeff() + 1e-3;
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff() / scale, 1e-5)
        << "rnea " << tau.transpose() << "\nlagrange " << expected.transpose();

    JointMatrix m;
    mass_matrix(c, d, m);
    const JointMatrix m_energy = mass_from_energy(c, q);
    EXPECT_LT((m - m_energy).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + m.cwiseAbs().maxCoeff()));
    EXPECT_TRUE(m.isApprox(m.transpose(), 1e-14));
    Eigen::SelfAdjointEigenSolver<JointMatrix> eig(m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // M qdd from the mass matrix equals RNEA with gravity and velocity removed.
    JointVector tau_inertial;
    inverse_dynamics(c, d, JointVector::Zero(n), qdd, 0.0, tau_inertial);
    EXPECT_LT((m * qdd - tau_inertial).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + scale));
  }
}

INSTANTIATE_TEST_SUITE_P(Devices, DynamicsAgainstLagrange,
                         ::testing::Values("two-link", "six-dof"));

TEST(TwoLinkGravity, MatchesClosedForm) {
  const DeviceModel m = load_device("two-link");
  const ChainModel c = test::chain_of(m);
  const double g = 9.81;
  const double m1 = m.joints[0].link.mass_kg, m2 = m.joints[1].link.mass_kg;
  const double l1 = m.joints[0].link.com_m.x(), l2 = m.joints[1].link.com_m.x();
  const double len1 = m.description.joints[1].placement.origin_m.x();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(2);
    q << angle(rng), angle(rng);
    const JointVector tau = test::gravity_torque(c, q);
    const double g2 = m2 * g * l2 * std::cos(q(0) + q(1));
    const double g1 = (m1 * l1 + m2 * len1) * g * std::cos(q(0)) + g2;
    EXPECT_NEAR(tau(0), g1, 1e-12);
    EXPECT_NEAR(tau(1), g2, 1e-12);
  }
}

}  // namespace
}  // namespace gravitas::plant
