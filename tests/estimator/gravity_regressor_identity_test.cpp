// The estimator's gravity regressor against the simulator's rigid-body gravity (an independent
// implementation: plant/rigid_body_dynamics, RNEA at zero velocity and acceleration): with the
// plant's true first moments the regressor gives the plant's gravity torque to rounding, for the
// shipped devices and for seeded random chains, at seeded random joint angles; and its derivative
// matches central differences of the regressor.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "estimator/gravity_model.hpp"
#include "plant/device_loader.hpp"
#include "plant/rigid_body_dynamics.hpp"
#include "tests/plant/test_support.hpp"

namespace gravitas::estimator {
namespace {

// The first moment of each of the chain's gravity terms (kg m), from the plant's true masses and
// centres of mass: the own-link term of joint i is m_i (c_i . d_i), the term along the next joint's
// origin o_{i+1} is M_{>i} |o_{i+1}|, or is absorbed into the own-link term as M_{>i} (o_{i+1} .
// d_i) when the origin lies along d_i. The regressor's model needs each true centre of mass on its
// CAD direction; the caller checks that.
Eigen::VectorXd true_first_moments(const ChainModel& chain, const plant::ChainModel& plant) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(chain.terms);
  for (int c = 0; c < chain.terms; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const int i = chain.term_joint[uc];
    const auto ui = static_cast<std::size_t>(i);
    double distal_mass = 0.0;
    for (int k = i + 1; k < plant.joint_count; ++k) {
      distal_mass += plant.mass_kg[static_cast<std::size_t>(k)];
    }
    const Eigen::Vector3d& d = chain.term_direction[uc];
    const bool own_link = c == 0 || chain.term_joint[uc - 1] != i;
    const Eigen::Vector3d next_origin =
        i + 1 < plant.joint_count ? plant.origin_m[ui + 1] : Eigen::Vector3d::Zero();
    if (own_link) {
      x(c) = plant.mass_kg[ui] * plant.com_m[ui].dot(d);
      const bool separate = c + 1 < chain.terms && chain.term_joint[uc + 1] == i;
      if (!separate) x(c) += distal_mass * next_origin.dot(d);
    } else {
      x(c) = distal_mass * next_origin.dot(d);
    }
  }
  return x;
}

// Worst |regressor * x - G| over `poses` random angle sets, relative to the largest |G|.
struct Agreement {
  double worst_n_m = 0.0;
  double largest_n_m = 0.0;
};

Agreement compare(const plant::DeviceDescription& description, const plant::ChainModel& plant,
                  std::mt19937_64& rng, int poses) {
  const ChainModel chain = make_chain_model(description);
  const Eigen::VectorXd x = true_first_moments(chain, plant);
  const int n = description.joint_count();
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  ChainData cd;
  GravityRegressor a;
  Agreement out;
  for (int p = 0; p < poses; ++p) {
    plant::JointVector theta(n);
    for (int j = 0; j < n; ++j) theta(j) = angle(rng);
    forward_kinematics(chain, cd, Eigen::VectorXd(theta));
    gravity_regressor(chain, cd, a);
    const plant::JointVector expected = plant::test::gravity_torque(plant, theta);
    const Eigen::VectorXd got = a * x;
    out.worst_n_m =
        std::max(out.worst_n_m, (got - Eigen::VectorXd(expected)).cwiseAbs().maxCoeff());
    out.largest_n_m = std::max(out.largest_n_m, expected.cwiseAbs().maxCoeff());
  }
  return out;
}

// Every true centre of mass lies on its CAD direction (the regressor's structural assumption).
void expect_com_on_cad_direction(const plant::DeviceDescription& d, const plant::ChainModel& c,
                                 const std::string& where) {
  for (int j = 0; j < d.joint_count(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    const Eigen::Vector3d dir = d.joints[u].com_direction.normalized();
    EXPECT_LT(c.com_m[u].cross(dir).norm(), 1e-15 + 1e-12 * c.com_m[u].norm())
        << where << " joint " << j + 1;
  }
}

// Rounding of a sum of a dozen products of O(1) numbers: a few ulps of the largest torque.
constexpr double kRelativeTolerance = 1e-12;

TEST(GravityRegressorIdentity, ShippedDevicesMatchThePlantsGravity) {
  for (const char* name : {"two-link", "six-dof"}) {
    const plant::DeviceModel model = plant::load_device(name);
    const plant::ChainModel plant = plant::test::chain_of(model);
    expect_com_on_cad_direction(model.description, plant, name);
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      std::mt19937_64 rng(seed);
      const Agreement r = compare(model.description, plant, rng, 50);
      ASSERT_GT(r.largest_n_m, 0.0) << name << " seed " << seed;
      EXPECT_LT(r.worst_n_m, kRelativeTolerance * r.largest_n_m)
          << name << " seed " << seed << ": worst " << r.worst_n_m << " N m of " << r.largest_n_m;
    }
  }
}

// A uniformly random rotation from the seeded stream (Eigen's UnitRandom uses std::rand).
Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

// A random chain of `joints` joints; with `on_direction`, each next origin lies along the
// previous link's centre of mass direction (the absorbed-term case of make_chain_model).
void random_chain(std::mt19937_64& rng, int joints, bool on_direction, plant::DeviceDescription& d,
                  plant::ChainModel& c) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> mass(0.01, 1.0), length(0.005, 0.3);
  d = plant::DeviceDescription{};
  d.name = "random";
  d.gravity_m_per_s2 = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * 9.81;
  c = plant::ChainModel{};
  c.joint_count = joints;
  c.gravity_m_per_s2 = d.gravity_m_per_s2;
  for (int j = 0; j < joints; ++j) {
    const auto u = static_cast<std::size_t>(j);
    plant::JointDescription jd;
    jd.name = std::to_string(j + 1);
    jd.placement.rotation = random_rotation(rng);
    const Eigen::Vector3d dir = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    jd.com_direction = dir;
    if (j > 0) {
      const Eigen::Vector3d previous = d.joints[u - 1].com_direction;
      jd.placement.origin_m =
          on_direction ? Eigen::Vector3d(previous * length(rng) * (normal(rng) < 0 ? -1.0 : 1.0))
                       : Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.1;
    }
    d.joints.push_back(jd);
    c.origin_m[u] = jd.placement.origin_m;
    c.rotation[u] = jd.placement.rotation;
    c.mass_kg[u] = mass(rng);
    c.com_m[u] = dir * length(rng);
    c.inertia_kg_m2[u] = Eigen::Matrix3d::Identity() * 1e-4;
  }
}

TEST(GravityRegressorIdentity, RandomChainsMatchThePlantsGravity) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    const int joints = 1 + static_cast<int>(seed % plant::kMaxJoints);
    const bool on_direction = seed % 3 == 0;
    plant::DeviceDescription d;
    plant::ChainModel c;
    random_chain(rng, joints, on_direction, d, c);
    const ChainModel chain = make_chain_model(d);
    // Separate origin terms unless the origins were put on the directions.
    EXPECT_EQ(chain.terms, on_direction ? joints : 2 * joints - 1) << "seed " << seed;
    const Agreement r = compare(d, c, rng, 20);
    ASSERT_GT(r.largest_n_m, 0.0) << "seed " << seed;
    EXPECT_LT(r.worst_n_m, kRelativeTolerance * r.largest_n_m)
        << "seed " << seed << " (" << joints << " joints): worst " << r.worst_n_m << " N m of "
        << r.largest_n_m;
  }
}

TEST(GravityRegressorIdentity, DerivativeMatchesCentralDifferences) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    const int joints = 1 + static_cast<int>(seed % plant::kMaxJoints);
    plant::DeviceDescription d;
    plant::ChainModel c;
    random_chain(rng, joints, false, d, c);
    const ChainModel chain = make_chain_model(d);
    std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
    Eigen::VectorXd theta(joints);
    for (int j = 0; j < joints; ++j) theta(j) = angle(rng);
    ChainData cd;
    GravityRegressor derivative, plus, minus;
    // Central differences: truncation O(h^2) = 1e-10 times the third derivative, rounding
    // O(eps / h) = 2e-11 times the regressor (both scale with |g|).
    constexpr double kStep = 1e-5;
    for (int k = 0; k < joints; ++k) {
      forward_kinematics(chain, cd, theta);
      gravity_regressor_derivative(chain, cd, k, derivative);
      Eigen::VectorXd shifted = theta;
      shifted(k) += kStep;
      forward_kinematics(chain, cd, shifted);
      gravity_regressor(chain, cd, plus);
      shifted(k) -= 2.0 * kStep;
      forward_kinematics(chain, cd, shifted);
      gravity_regressor(chain, cd, minus);
      const GravityRegressor numeric = (plus - minus) / (2.0 * kStep);
      EXPECT_LT((derivative - numeric).cwiseAbs().maxCoeff(), 1e-8 * 9.81)
          << "seed " << seed << " joint " << k + 1;
    }
  }
}

}  // namespace
}  // namespace gravitas::estimator
