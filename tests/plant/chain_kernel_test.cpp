// The simulator's forward dynamics (chain_kernel.hpp) against the general reference of
// rigid_body_dynamics.hpp: world-frame kinematics, RNEA, the link-Jacobian mass matrix and
// Eigen's LLT with the locked joints' rows and columns replaced by the identity's. Both paths of
// the kernel (planar and spatial) on the devices and on random chains with general placements,
// offsets along every axis and full inertia tensors.
#include "plant/chain_kernel.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "test_support.hpp"

namespace gravitas::plant {
namespace {

using Locks = std::array<bool, kMaxJoints>;

JointVector reference_accelerations(const ChainModel& c, const JointVector& q,
                                    const JointVector& qd, const JointVector& tau,
                                    const Locks& locked) {
  const int n = c.joint_count;
  ChainData d;
  forward_kinematics(c, d, q);
  JointVector bias;
  inverse_dynamics(c, d, qd, JointVector::Zero(n), 1.0, bias);
  JointMatrix m;
  mass_matrix(c, d, m);
  JointVector rhs = tau - bias;
  for (int j = 0; j < n; ++j) {
    if (!locked[static_cast<std::size_t>(j)]) continue;
    m.row(j).setZero();
    m.col(j).setZero();
    m(j, j) = 1.0;
    rhs(j) = 0.0;
  }
  return m.llt().solve(rhs);
}

/// Every lock pattern of the chain at `trials` random states.
void expect_matches_reference(const ChainModel& c, std::mt19937_64& rng, int trials) {
  const int n = c.joint_count;
  const ChainKernel kernel = make_chain_kernel(c);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < trials; ++trial) {
    JointVector q(n);
    JointVector qd(n);
    JointVector tau(n);
    for (int j = 0; j < n; ++j) {
      q(j) = 3.0 * unit(rng);
      qd(j) = 5.0 * unit(rng);
      tau(j) = unit(rng);
    }
    for (int mask = 0; mask < (1 << n); ++mask) {
      Locks locked{};
      for (int j = 0; j < n; ++j) locked[static_cast<std::size_t>(j)] = ((mask >> j) & 1) != 0;
      const JointVector expected = reference_accelerations(c, q, qd, tau, locked);
      JointVector qdd;
      forward_dynamics(kernel, q, qd, tau, locked, qdd);
      ASSERT_EQ(qdd.size(), n);
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-11 * scale)
          << "trial " << trial << " locks " << mask << "\nkernel    " << qdd.transpose()
          << "\nreference " << expected.transpose();
      for (int j = 0; j < n; ++j) {
        if (locked[static_cast<std::size_t>(j)]) {
          EXPECT_EQ(qdd(j), 0.0);
        }
      }
    }
  }
}

TEST(ChainKernel, DevicesTakeTheirPath) {
  EXPECT_TRUE(make_chain_kernel(test::chain_of(load_device("two-link"))).planar);
  EXPECT_FALSE(make_chain_kernel(test::chain_of(load_device("six-dof"))).planar);
}

TEST(ChainKernel, MatchesReferenceOnTheDevices) {
  std::mt19937_64 rng(1);
  for (const char* device : {"two-link", "six-dof"}) {
    SCOPED_TRACE(device);
    expect_matches_reference(test::chain_of(load_device(device)), rng, 10);
  }
}

TEST(ChainKernel, MatchesReferenceOnRandomChains) {
  std::mt19937_64 rng(2);
  for (const bool planar : {false, true}) {
    for (int n = 1; n <= kMaxJoints; ++n) {
      SCOPED_TRACE(std::string(planar ? "planar" : "spatial") + " chain of " + std::to_string(n));
      const ChainModel c = test::random_chain(n, planar, rng);
      ASSERT_EQ(make_chain_kernel(c).planar, planar);
      expect_matches_reference(c, rng, 3);
    }
  }
}

TEST(ChainKernel, TrigNearMatchesTheLibraryFunctions) {
  for (const double reference : {-2.9, -1.0, -1e-3, 0.0, 0.4, 1.5707963267948966, 3.1}) {
    const double c0 = std::cos(reference);
    const double s0 = std::sin(reference);
    for (double d = -0.07; d <= 0.07; d += 0.0007) {
      const double theta = reference + d;
      JointTrig ref;
      ref.cos_theta[0] = c0;
      ref.sin_theta[0] = s0;
      JointTrig out;
      trig_near<1>({reference}, ref, std::span<const double, 1>(&theta, 1), out);
      EXPECT_NEAR(out.cos_theta[0], std::cos(theta), 4e-16)
          << "reference " << reference << " theta " << theta;
      EXPECT_NEAR(out.sin_theta[0], std::sin(theta), 4e-16)
          << "reference " << reference << " theta " << theta;
    }
  }
}

}  // namespace
}  // namespace gravitas::plant
