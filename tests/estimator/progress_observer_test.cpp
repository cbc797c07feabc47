// The calibration's progress observer: told at every phase change in the procedure's order and
// periodically in between, and the result is bit for bit the one of a run without it.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

class Recorder final : public CalibrationObserver {
 public:
  void on_progress(const CalibrationProgress& p) override {
    seen.push_back({p.time_s, p.joint, std::string(p.phase), p.step, p.steps, p.phase_changed});
  }
  [[nodiscard]] double period_s() const override { return 2.5; }
  struct Seen {
    double time_s;
    int joint;
    std::string phase;
    int step;
    int steps;
    bool phase_changed;
  };
  std::vector<Seen> seen;
};

// Same bits, NaN included.
void expect_same(double a, double b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
}

void expect_identical(const CalibrationResult& a, const CalibrationResult& b) {
  EXPECT_EQ(a.status, b.status);
  expect_same(a.sim_time_s, b.sim_time_s, "sim_time_s");
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const auto& x = a.joints[j];
    const auto& y = b.joints[j];
    const std::string at = "joint " + std::to_string(j + 1) + " ";
    EXPECT_EQ(x.status, y.status) << at;
    EXPECT_EQ(x.reason, y.reason) << at;
    for (const auto& [name, u, v] :
         {std::tuple{"gain", x.gain_deg_per_v, y.gain_deg_per_v},
          {"offset", x.offset_deg, y.offset_deg},
          {"converged_after", x.converged_after_s, y.converged_after_s},
          {"gravity_moment", x.gravity_moment_n_m, y.gravity_moment_n_m},
          {"coulomb", x.coulomb_friction_n_m, y.coulomb_friction_n_m},
          {"residual", x.torque_residual_rms_n_m, y.torque_residual_rms_n_m},
          {"current", x.max_current_fraction, y.max_current_fraction},
          {"reversal", x.reversal_distortion, y.reversal_distortion}}) {
      expect_same(u, v, at + name);
    }
    ASSERT_EQ(x.polynomial.size(), y.polynomial.size()) << at;
    for (std::size_t k = 0; k < x.polynomial.size(); ++k) {
      expect_same(x.polynomial[k], y.polynomial[k], at + "polynomial");
    }
  }
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].phase, b.trace[i].phase);
    ASSERT_EQ(a.trace[i].parameters.size(), b.trace[i].parameters.size());
    for (std::size_t k = 0; k < a.trace[i].parameters.size(); ++k) {
      expect_same(a.trace[i].parameters[k], b.trace[i].parameters[k], "trace");
    }
  }
}

TEST(ProgressObserver, ReportsPhasesInOrderAndLeavesTheResultBitIdentical) {
  REQUIRE_OPTIMISED_BUILD();
  const auto device = plant::load_device("two-link");
  const auto options = options_for(Method::kDefault);
  plant::SimulatedHand plain_hand(device, 3);
  const CalibrationResult plain = calibrate(plain_hand, options);
  plant::SimulatedHand observed_hand(device, 3);
  Recorder recorder;
  const CalibrationResult observed = calibrate(observed_hand, options, {}, &recorder);
  expect_identical(plain, observed);
  ASSERT_EQ(plain.status, "ok");

  // The phase changes: per joint (default method: no friction phase) gain, backlash,
  // antagonism; then the offsets (the fit, the first joint's second-pose sweep, the fit again)
  // and the end.
  std::vector<std::string> changes;
  for (const auto& s : recorder.seen) {
    if (s.phase_changed) {
      changes.push_back(std::to_string(s.joint) + " " + s.phase + " " + std::to_string(s.step) +
                        "/" + std::to_string(s.steps));
    }
  }
  const std::vector<std::string> expected{
      "1 gain 0/3",       "1 backlash 0/3", "1 antagonism 0/3", "2 gain 1/3",   "2 backlash 1/3",
      "2 antagonism 1/3", "0 offset 2/3",   "1 offset 2/3",     "0 offset 2/3", "0 done 3/3"};
  EXPECT_EQ(changes, expected);

  // Periodic reports in between, at most period_s() apart, simulated time never going back.
  ASSERT_GT(recorder.seen.size(), changes.size() + 5);
  for (std::size_t i = 1; i < recorder.seen.size(); ++i) {
    const auto& before = recorder.seen[i - 1];
    const auto& now = recorder.seen[i];
    EXPECT_GE(now.time_s, before.time_s) << i;
    if (!now.phase_changed) {
      EXPECT_LE(now.time_s - before.time_s, 2.5 + 0.002) << i;
      EXPECT_EQ(now.phase, before.phase) << i;
    }
  }
  EXPECT_DOUBLE_EQ(recorder.seen.back().time_s, observed.sim_time_s);
}

}  // namespace
}  // namespace gravitas::estimator
