// The joint offset fit (Gauss-Newton over the offsets, first moments and per-sweep inertia and
// friction linear) on synthetic sweeps of the two-link chain with a known answer. The torques
// come from the fit's own model on the central-difference derivatives it uses; without
// smoothing (0 stages pass the samples through bit for bit) the noise-free answer is exact. With
// white torque noise the 95 % offset intervals cover the truth at about the nominal rate; a
// joint's torque scale is recovered from a second pose; degenerate input gives the documented
// reason.
#include "estimator/offset_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"
#include "plant/device_loader.hpp"

namespace gravitas::estimator {
namespace {

constexpr double kDt = 1e-3;
constexpr double kDuration = 20.0;
constexpr int kJoints = 2;

struct Truth {
  double gain_deg_per_v[kJoints] = {-7.6, 7.1};
  double offset_deg[kJoints] = {0.0, 0.0};
  double lock_v[kJoints] = {0.0, 0.0};  ///< where each joint rests while the other sweeps
  Eigen::VectorXd first_moment;         ///< one per chain term
  double inertia = 0.002, viscous = 0.01, coulomb = 0.02;
};

struct Problem {
  ChainModel chain;
  Truth truth;
  OffsetFitInput input;
  std::vector<RecordedSegment> segments;
  std::vector<const RecordedSegment*> pointers;
};

BatchOptions unsmoothed() {
  BatchOptions o;
  o.smoothing_stages = 0;
  return o;
}

// One sweep of joint j (two incommensurate sines of the scaled value), the other joint at rest.
// `gravity_scale`: the swept joint's torque is that times the chain's gravity (a torque constant
// off the datasheet); `other_lock_v`: where the other joint rests, if not at its lock_v.
RecordedSegment sweep(const Problem& p, int j, std::mt19937_64& rng, double noise_sd,
                      const BatchOptions& o, double load_friction = 0.0, double gravity_scale = 1.0,
                      const double* other_lock_v = nullptr) {
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  const double p1 = phase(rng), p2 = phase(rng);
  std::normal_distribution<double> noise(0.0, noise_sd > 0.0 ? noise_sd : 1.0);
  const auto n = static_cast<std::size_t>(kDuration / kDt);
  RecordedSegment seg;
  seg.moving = {j};
  seg.position_v.assign(kJoints, std::vector<double>(n));
  std::vector<double> scaled(n);
  const SensorScaling& sc = p.input.scaling[static_cast<std::size_t>(j)];
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    scaled[i] = 0.6 * std::sin(2.0 * std::numbers::pi * t / 4.0 + p1) +
                0.2 * std::sin(2.0 * std::numbers::pi * t / 1.3 + p2);
    for (int k = 0; k < kJoints; ++k) {
      seg.position_v[static_cast<std::size_t>(k)][i] = k == j ? sc.to_volts(scaled[i])
                                                       : other_lock_v != nullptr
                                                           ? *other_lock_v
                                                           : p.truth.lock_v[k];
    }
  }
  // The scaled value the fit differentiates is to_scaled of the volts: use the same numbers.
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] = sc.to_scaled(seg.position_v[static_cast<std::size_t>(j)][i]);
  }
  std::vector<double> rate, acceleration;
  differentiate(scaled, kDt, rate, acceleration);
  seg.torque_n_m.assign(1, std::vector<double>(n));
  ChainData cd;
  GravityRegressor a;
  Eigen::VectorXd theta(kJoints);
  const double sign = p.truth.gain_deg_per_v[j] >= 0.0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < kJoints; ++k) {
      theta(k) = (p.truth.gain_deg_per_v[k] * seg.position_v[static_cast<std::size_t>(k)][i] +
                  p.truth.offset_deg[k]) *
                 kRadPerDeg;
    }
    forward_kinematics(p.chain, cd, theta);
    gravity_regressor(p.chain, cd, a);
    const double gravity = gravity_scale * sign * a.row(j).dot(p.truth.first_moment);
    seg.torque_n_m[0][i] = gravity + p.truth.inertia * acceleration[i] + p.truth.viscous * rate[i] +
                           (p.truth.coulomb + load_friction * std::abs(gravity)) *
                               std::tanh(rate[i] / o.coulomb_velocity_scale) +
                           (noise_sd > 0.0 ? noise(rng) : 0.0);
  }
  seg.valid.assign(n, 1);
  return seg;
}

// Filled in place: the input points at the chain and the pointers at the segments.
void make_problem(Problem& p, std::uint64_t seed, double noise_sd, const BatchOptions& o,
                  double load_friction = 0.0) {
  const plant::DeviceModel device = plant::load_device("two-link");
  p.chain = make_chain_model(device.description);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-30.0, 30.0), lock(-3.0, 3.0), moment(0.01, 0.05);
  for (int j = 0; j < kJoints; ++j) {
    p.truth.offset_deg[j] = offset(rng);
    p.truth.lock_v[j] = lock(rng);
  }
  p.truth.first_moment.resize(p.chain.terms);
  for (int c = 0; c < p.chain.terms; ++c) p.truth.first_moment(c) = moment(rng);
  p.input.chain = &p.chain;
  for (const auto& jd : device.description.joints) p.input.scaling.push_back(scaling_for_joint(jd));
  for (int j = 0; j < kJoints; ++j) {
    p.input.gain_deg_per_v.push_back(p.truth.gain_deg_per_v[j]);
    // Gauss-Newton starts from the calibration's cosine phases, a few degrees off.
    p.input.initial_offset_deg.push_back(p.truth.offset_deg[j] + (j == 0 ? 2.0 : -1.5));
    p.input.estimate_offset.push_back(true);
  }
  p.input.dt_s = kDt;
  for (int j = 0; j < kJoints; ++j) {
    p.segments.push_back(sweep(p, j, rng, noise_sd, o, load_friction));
  }
  for (const RecordedSegment& s : p.segments) p.pointers.push_back(&s);
}

// Joint 2's torque reads 4 % high (its motors' torque constant off the datasheet). With joint 1
// swept at two poses of joint 2 and joint 2's scale free, the fit recovers the offsets and the
// scale exactly; with the scale held at 1 the shared moments cannot absorb it and the offsets
// move (the error the second-pose sweep exists for).
TEST(OffsetFit, RecoversATorqueScaleFromASecondPose) {
  const BatchOptions o = unsmoothed();
  constexpr double kScale = 1.04;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Problem p;
    make_problem(p, seed, 0.0, o);
    std::mt19937_64 rng(seed + 100);
    p.segments[1] = sweep(p, 1, rng, 0.0, o, 0.0, kScale);
    const double second_pose_v = p.truth.lock_v[1] + 4.0;
    p.segments.push_back(sweep(p, 0, rng, 0.0, o, 0.0, 1.0, &second_pose_v));
    p.pointers.clear();
    for (const RecordedSegment& seg : p.segments) p.pointers.push_back(&seg);
    p.input.estimate_scale = {false, true};
    const OffsetFit fit = fit_offsets(p.input, p.pointers, o);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.reason;
    EXPECT_NEAR(fit.torque_scale[1], kScale, 1e-8) << "seed " << seed;
    EXPECT_EQ(fit.torque_scale[0], 1.0) << "seed " << seed;
    EXPECT_GT(fit.torque_scale_sd[1], 0.0) << "seed " << seed;
    for (int j = 0; j < kJoints; ++j) {
      const auto u = static_cast<std::size_t>(j);
      EXPECT_TRUE(fit.offset_identifiable[u]) << "seed " << seed << " joint " << j + 1;
      EXPECT_NEAR(fit.offset_deg[u], p.truth.offset_deg[j], 1e-7) << "seed " << seed;
    }
    p.input.estimate_scale.clear();
    const OffsetFit fixed = fit_offsets(p.input, p.pointers, o);
    ASSERT_TRUE(fixed.ok) << "seed " << seed << ": " << fixed.reason;
    double worst = 0.0;
    for (int j = 0; j < kJoints; ++j) {
      worst = std::max(
          worst, std::abs(fixed.offset_deg[static_cast<std::size_t>(j)] - p.truth.offset_deg[j]));
    }
    EXPECT_GT(worst, 0.05) << "seed " << seed << ": the scale left no mark on the offsets";
  }
}

TEST(OffsetFit, RecoversExactOffsetsAndMomentsWithoutNoise) {
  const BatchOptions o = unsmoothed();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Problem p;
    make_problem(p, seed, 0.0, o);
    const OffsetFit fit = fit_offsets(p.input, p.pointers, o);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.reason;
    for (int j = 0; j < kJoints; ++j) {
      const auto u = static_cast<std::size_t>(j);
      EXPECT_TRUE(fit.offset_identifiable[u]) << "seed " << seed << " joint " << j + 1;
      // Gauss-Newton stops after a step below 1e-5 rad; what is left is of its square.
      EXPECT_NEAR(fit.offset_deg[u], p.truth.offset_deg[j], 1e-8) << "seed " << seed;
      // No model error: the up-sweep and down-sweep fits agree with the joint one.
      EXPECT_NEAR(fit.offset_balance_shift_deg[u], 0.0, 1e-6) << "seed " << seed;
    }
    ASSERT_EQ(fit.first_moment_kg_m.size(), static_cast<std::size_t>(p.chain.terms));
    for (int c = 0; c < p.chain.terms; ++c) {
      EXPECT_NEAR(fit.first_moment_kg_m[static_cast<std::size_t>(c)], p.truth.first_moment(c),
                  1e-8 * p.truth.first_moment(c))
          << "seed " << seed << " term " << c;
    }
  }
}

// Friction that grows with the gravity load (not in the model) acts oppositely in the two sweep
// directions. The up-sweep and down-sweep fits then disagree, and the offset's distance from
// their mean (the balance shift the calibration's interval uses) is the offset's error, since
// this model error has no part common to both directions.
TEST(OffsetFit, BalanceShiftTracksDirectionalModelError) {
  // These sweeps are sums of two sines, not the calibration's triangles, and which rows count
  // decides how much of the load-dependent friction each direction's fit sees: kept above half
  // the sweep speed, the shift is within 2.3 % of the error; above 0.8 (the calibration's
  // default, made for triangles) it missed by 6 % (seed 10, joint 1); with every row, by up to
  // 0.71 deg (seed 1: the slow rows near the sines' turning points, where the smooth sign is
  // not saturated).
  BatchOptions o = unsmoothed();
  o.min_speed_fraction = 0.5;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Problem p;
    make_problem(p, seed, 0.0, o, 0.3);
    const OffsetFit fit = fit_offsets(p.input, p.pointers, o);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.reason;
    for (std::size_t u = 0; u < kJoints; ++u) {
      const double error = fit.offset_deg[u] - p.truth.offset_deg[u];
      // Measured: within 2.3 % of the error (0.01-1.2 deg) on seeds 1-10, while the split is
      // 20-80 times the error; a shift of the wrong sign or scale misses by its whole size.
      EXPECT_NEAR(fit.offset_balance_shift_deg[u], error, 0.05 * std::abs(error) + 1e-4)
          << "seed " << seed << " joint " << u + 1 << " (split " << fit.offset_split_deg[u]
          << " deg)";
    }
  }
}

TEST(OffsetFit, IntervalsCoverTheTruthAtTheNominalRate) {
  const BatchOptions o = unsmoothed();
  constexpr int kSeeds = 100;
  int covered[kJoints] = {0, 0};
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    Problem p;
    make_problem(p, seed, 0.01, o);
    const OffsetFit fit = fit_offsets(p.input, p.pointers, o);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.reason;
    const double t = student_t_975(fit.blocks - 1);
    for (int j = 0; j < kJoints; ++j) {
      const auto u = static_cast<std::size_t>(j);
      ASSERT_GT(fit.offset_sd_deg[u], 0.0) << "seed " << seed;
      if (std::abs(fit.offset_deg[u] - p.truth.offset_deg[j]) <= t * fit.offset_sd_deg[u]) {
        ++covered[j];
      }
    }
  }
  // 100 seeds: the binomial standard deviation of a 95 % rate is 2.2 %. The statistical
  // interval alone covers a little below nominal (400 seeds: 352 and 358, 88-90 %: 20 blocks
  // for 10 parameters, where the cluster-robust covariance runs low); the calibration widens it
  // by twice the up/down balance shift. At least 86 still catches a covariance off by a factor of
  // two (68 %).
  std::printf("%d seeds: offset 1 covered %d, offset 2 %d\n", kSeeds, covered[0], covered[1]);
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_GE(covered[j], 86) << "joint " << j + 1 << ": " << covered[j] << " of " << kSeeds;
  }
}

TEST(OffsetFit, TooFewSamplesGiveTheReason) {
  const BatchOptions o = unsmoothed();
  Problem p;
  make_problem(p, 1, 0.0, o);
  for (RecordedSegment& s : p.segments) {
    for (auto& q : s.position_v) q.resize(400);
    s.torque_n_m[0].resize(400);
    s.valid.resize(400);
  }
  const OffsetFit short_fit = fit_offsets(p.input, p.pointers, o);
  EXPECT_FALSE(short_fit.ok);
  EXPECT_EQ(short_fit.reason, "too few usable samples for the offset fit");
  const OffsetFit none = fit_offsets(p.input, {}, o);
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.reason, "too few usable samples for the offset fit");
  // Every sample marked invalid: nothing usable either.
  Problem q;
  make_problem(q, 2, 0.0, o);
  for (RecordedSegment& s : q.segments) s.valid.assign(s.valid.size(), 0);
  const OffsetFit invalid = fit_offsets(q.input, q.pointers, o);
  EXPECT_FALSE(invalid.ok);
  EXPECT_EQ(invalid.reason, "too few usable samples for the offset fit");
}

}  // namespace
}  // namespace gravitas::estimator
