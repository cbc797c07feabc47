// The progress line of `gravitas calibrate` and the observer that writes it, without a terminal.
#include "daemon/cli/calibration_progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace gravitas::daemon::cli {
namespace {

estimator::CalibrationProgress at(int joint, const char* phase, double time_s, int step,
                                  int steps) {
  estimator::CalibrationProgress p;
  p.joint = joint;
  p.phase = phase;
  p.time_s = time_s;
  p.step = step;
  p.steps = steps;
  return p;
}

TEST(CalibrationProgress, ShowsJointPhaseSimulatedSecondsAndNoEtaBeforeAStepIsDone) {
  EXPECT_EQ(progress_text({1, 1, at(2, "gain", 12.46, 0, 3), 0.8}),
            "joint 2 gain  12.5 s simulated  ETA --:--");
  EXPECT_EQ(progress_text({1, 1, at(0, "offset", 40.0, 2, 3), 2.0}),
            "offset  40.0 s simulated  ETA 0:01");
}

TEST(CalibrationProgress, EtaCountsTheRemainingStepsOfEveryTrial) {
  // Trial 2 of 4, one of its 2 steps done: 1.5 of 4 trials in 30 s, 2.5 left: 50 s.
  EXPECT_EQ(progress_text({2, 4, at(1, "backlash", 20.0, 1, 2), 30.0}),
            "trial 2/4  joint 1 backlash  20.0 s simulated  ETA 0:50");
  // Minutes: one of 10 trials done in 65 s, 9 left: 585 s.
  EXPECT_EQ(progress_text({2, 10, at(1, "gain", 1.0, 0, 3), 65.0}),
            "trial 2/10  joint 1 gain  1.0 s simulated  ETA 9:45");
}

TEST(CalibrationProgress, TheTerminalObserverRewritesOneLineAndClearsIt) {
  std::ostringstream out;
  TerminalProgress progress(out, 1);
  progress.on_progress(at(1, "gain", 0.0, 0, 3));
  progress.on_progress(at(1, "gain", 0.5, 0, 3));
  progress.clear();
  const std::string text = out.str();
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  EXPECT_EQ(text.rfind("\r\x1b[K"), text.size() - 4) << text;
  EXPECT_NE(text.find("\rjoint 1 gain  0.5 s simulated"), std::string::npos) << text;
}

}  // namespace
}  // namespace gravitas::daemon::cli
