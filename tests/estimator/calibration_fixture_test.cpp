#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimator/calibration.hpp"
#include "ideal_two_link.hpp"

namespace gravitas::estimator {
namespace {

TEST(CalibrationOnFixture, DefaultMethodRecoversTruth) {
  testing::IdealTwoLinkTruth truth;
  testing::IdealTwoLink hw(truth, 7);
  const CalibrationResult r = calibrate(hw, options_for(Method::kDefault));
  for (const auto& j : r.joints) {
    const int i = j.joint - 1;
    std::printf(
        "joint %d status %d (%s) gain %.4f (%.4f) [%.4f %.4f] offset %.4f (%.4f) [%.4f %.4f] "
        "settle %.2f A %.4f res %.4f cf %.4f\n",
        j.joint, static_cast<int>(j.status), j.reason.c_str(), j.gain_deg_per_v,
        truth.gain_deg_per_v[i], j.gain_ci95_deg_per_v[0], j.gain_ci95_deg_per_v[1], j.offset_deg,
        truth.offset_deg[i], j.offset_ci95_deg[0], j.offset_ci95_deg[1], j.converged_after_s,
        j.gravity_moment_n_m, j.torque_residual_rms_n_m, j.coulomb_friction_n_m);
    EXPECT_NEAR(j.gain_deg_per_v / truth.gain_deg_per_v[i], 1.0, 0.003);
    EXPECT_NEAR(j.offset_deg, truth.offset_deg[i], 0.2);
  }
  std::printf("sim %.1f s\n", r.sim_time_s);
}

TEST(CalibrationOptions, RejectsNonPositiveTrackingWeightPerDamping) {
  testing::IdealTwoLinkTruth truth;
  testing::IdealTwoLink hw(truth, 7);
  CalibrationOptions o = options_for(Method::kDefault);
  for (const double bad : {0.0, -0.2, std::numeric_limits<double>::quiet_NaN()}) {
    o.control.tracking_weight_per_damping = bad;
    EXPECT_THROW((void)make_calibration_model(hw.description(), o), std::invalid_argument) << bad;
  }
}

TEST(CalibrationOptions, RejectsAProcedureThatLeavesNothingToFit) {
  testing::IdealTwoLinkTruth truth;
  testing::IdealTwoLink hw(truth, 7);
  const auto rejected = [&](const CalibrationOptions& o) {
    try {
      (void)make_calibration_model(hw.description(), o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CalibrationOptions o = options_for(Method::kDefault);
  EXPECT_EQ(rejected(o), "");
  o.gain.fit_from_s = o.gain.phase_s - 0.5 * o.gain.period_s;
  EXPECT_NE(rejected(o).find("gain.fit_from_s"), std::string::npos) << rejected(o);
  o.gain.fit_from_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(rejected(o).find("gain.fit_from_s"), std::string::npos) << rejected(o);
  o = options_for(Method::kDefault);
  for (const int bad : {-1, 11}) {
    o.friction.periods = bad;
    EXPECT_NE(rejected(o).find("friction.periods"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace gravitas::estimator

namespace gravitas::estimator {
namespace {

TEST(CalibrationOnFixture, PaperMethodWithinEnvelope) {
  testing::IdealTwoLinkTruth truth;
  testing::IdealTwoLink hw(truth, 11);
  const CalibrationResult r = calibrate(hw, options_for(Method::kPaper));
  for (const auto& j : r.joints) {
    const int i = j.joint - 1;
    std::printf("paper joint %d status %d (%s) gain %.4f offset %.4f settle %.2f\n", j.joint,
                static_cast<int>(j.status), j.reason.c_str(), j.gain_deg_per_v, j.offset_deg,
                j.converged_after_s);
    EXPECT_NEAR(j.gain_deg_per_v / truth.gain_deg_per_v[i], 1.0, 0.05);
    EXPECT_NEAR(j.offset_deg, truth.offset_deg[i], 1.0);
  }
  std::printf("sim %.1f s\n", r.sim_time_s);
}

}  // namespace
}  // namespace gravitas::estimator
