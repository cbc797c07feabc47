// Live mode against the real gravitasd (estimator runner, test mode) over loopback DDS: a stuck
// sensor injected through the command interface is an ERROR in its onset cycle, the healthy
// cycles before it raise no alarm, and without --test-mode the injection is refused.
#include "daemon/harness/live_run.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/daemon/child_process.hpp"

namespace gravitas::daemon::harness {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

class LiveRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gravitas-live-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "live.toml") << R"(
[schedule]
interval = "1h"
[[device]]
id = "hand-live"
model = "two-link"
seed = 17
)";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<test::ChildProcess> start(int domain, bool test_mode) {
    std::vector<std::string> args{
        GRAVITASD_PATH,         "--config", (dir_ / "live.toml").string(), "--domain",
        std::to_string(domain), "--db",     (dir_ / "history.db").string()};
    if (test_mode) args.push_back("--test-mode");
    return std::make_unique<test::ChildProcess>(args, std::map<std::string, std::string>{},
                                                (dir_ / "gravitasd.log").string());
  }

  fs::path dir_;
};

LiveOptions options_for_domain(int domain) {
  LiveOptions options;
  options.domain_id = domain;
  options.device_id = "hand-live";
  options.cycle_timeout = milliseconds(60000);
  return options;
}

Scenario stuck_scenario() {
  return parse_scenario(R"(
device = "two-link"
seed = 1
cycles = 3
[[fault]]
joint = 2
kind = "sensor_stuck"
onset_cycle = 2
profile = "step"
)",
                        "live-stuck");
}

TEST_F(LiveRun, StuckSensorIsAnErrorInItsOnsetCycle) {
  constexpr int kDomain = 201;
  auto daemon = start(kDomain, true);
  const LiveOptions options = options_for_domain(kDomain);
  std::ostringstream log;
  const std::atomic<bool> stop{false};
  const ScenarioOutcome out = run_live(stuck_scenario(), options, log, stop);
  ASSERT_EQ(out.cycles.size(), 3U) << log.str() << daemon->stderr_text();
  EXPECT_EQ(out.healthy_joint_cycles, 4) << log.str();
  EXPECT_EQ(out.false_alarms, 0) << log.str();
  const FaultOutcome& stuck = out.faults.at(0);
  EXPECT_TRUE(stuck.detected) << log.str();
  EXPECT_EQ(stuck.delay_cycles, 0) << log.str();
  EXPECT_EQ(stuck.level, diagnostics::Level::kError) << log.str();
  EXPECT_EQ(stuck.isolated_kind, plant::FaultKind::kSensorStuck) << log.str();
  EXPECT_EQ(stuck.isolated_joint, 2) << log.str();
  EXPECT_EQ(stuck.self_test_cause, estimator::FailureCause::kSensorStuck) << log.str();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0);
}

TEST_F(LiveRun, WithoutTestModeTheInjectionIsRefused) {
  constexpr int kDomain = 202;
  auto daemon = start(kDomain, false);
  const LiveOptions options = options_for_domain(kDomain);
  std::ostringstream log;
  const std::atomic<bool> stop{false};
  try {
    (void)run_live(stuck_scenario(), options, log, stop);
    ADD_FAILURE() << "the live run should have been refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--test-mode"), std::string::npos) << e.what();
  }
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0);
}

}  // namespace
}  // namespace gravitas::daemon::harness
