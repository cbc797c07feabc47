// Process tests of devices behind a driver plugin: the real gravitasd calibrates through the
// simulator plugin (the code path a real driver takes), refuses broken plugins with the loader's
// message, records a calibration the device did not permit or an abort interrupted as
// `interrupted` (never a fault), with every joint braked at the sample the stop was seen.
// Real processes, a real SQLite file, Fast DDS on loopback.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include "daemon/dds/command_client.hpp"
#include "daemon/store/history_reader.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 196;

std::string driver_device(const std::string& driver, const std::string& driver_config,
                          const std::string& model = "two-link") {
  return "[[device]]\nid = \"hand-1\"\nmodel = \"" + model + "\"\ndriver = \"" + driver +
         "\"\ndriver_config = \"" + driver_config + "\"\n";
}

TEST_F(GravitasdTest, ADeviceBehindTheSimulatorPluginIsCalibratedThroughIt) {
  const auto config = write_config(
      "plugin.toml", "[schedule]\ninterval = \"1h\"\n" +
                         driver_device(simulator_driver_path(), "model=two-link; seed=7"));
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--cycles", "1"});
  ASSERT_EQ(daemon->wait(milliseconds(60000)), 0) << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("hand-1 cycle 1: ok"), std::string::npos)
      << daemon->stderr_text();
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  const auto cycle = history.cycle(1, false);
  ASSERT_TRUE(cycle);
  EXPECT_EQ(cycle->result.status, "ok");
  ASSERT_EQ(cycle->result.joints.size(), 2U);
  for (const auto& joint : cycle->result.joints) {
    EXPECT_TRUE(std::isfinite(joint.gain_deg_per_v)) << joint.joint;
  }
  EXPECT_FALSE(cycle->result.interrupted);
}

// A driver that leaves its description to a file beside it (the simulator told not to describe
// itself), with the shipped description-only example: the same calibration path.
TEST_F(GravitasdTest, ADriverDescribedByAFileBesideItIsCalibrated) {
  const auto config = write_config(
      "described.toml",
      "[schedule]\ninterval = \"1h\"\n" +
          driver_device(simulator_driver_path(), "model=two-link; seed=4; describe=false") +
          "description = \"" + GRAVITAS_SOURCE_DIR +
          "/plant/driver/examples/two-link-description.toml\"\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--cycles", "1"});
  ASSERT_EQ(daemon->wait(milliseconds(60000)), 0) << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("hand-1 cycle 1: ok"), std::string::npos)
      << daemon->stderr_text();
}

TEST_F(GravitasdTest, ABrokenDriverIsRefusedAtStartWithTheLoadersMessage) {
  const struct {
    const char* path;
    const char* message;
  } cases[] = {{BROKEN_VERSION_DRIVER_PATH, "was built for driver ABI version 99"},
               {BROKEN_NO_ENTRY_DRIVER_PATH, "does not export gravitas_driver_entry"},
               {BROKEN_MISSING_CALL_DRIVER_PATH, "has no `read` call"},
               {"/nonexistent/libdriver.so", "cannot be loaded"}};
  int n = 0;
  for (const auto& c : cases) {
    const auto config = write_config("broken" + std::to_string(n) + ".toml",
                                     driver_device(c.path, "model=two-link"));
    auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)}, {},
                        "broken" + std::to_string(n++) + ".log");
    EXPECT_EQ(daemon->wait(milliseconds(20000)), 2) << daemon->stderr_text();
    EXPECT_NE(daemon->stderr_text().find(c.message), std::string::npos) << daemon->stderr_text();
    EXPECT_NE(daemon->stderr_text().find("hand-1"), std::string::npos) << daemon->stderr_text();
  }
}

TEST_F(GravitasdTest, ADeviceThatRefusesMotionIsNotMovedAndItsHealthSaysWhy) {
  gdds::Participant p(kDomain + 1, gdds::NetworkSettings{}, "test-driver-refusal");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  const auto config = write_config(
      "refuse.toml", "[schedule]\ninterval = \"1h\"\n" +
                         driver_device(simulator_driver_path(),
                                       "model=two-link; refuse_motion=an operator holds it"));
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain + 1)});
  const auto samples = collect(
      health, [](const auto& all) { return all.size() >= 2; }, milliseconds(30000));
  ASSERT_GE(samples.size(), 2U) << daemon->stderr_text();
  for (const auto& s : samples) {
    EXPECT_EQ(s.level(), 1) << "WARN: not verified yet; " << s.message();
    EXPECT_NE(s.message().find("calibration interrupted: motion is not permitted: an operator "
                               "holds it"),
              std::string::npos)
        << s.message();
  }
  EXPECT_TRUE(wait_for_log(*daemon, "calibration interrupted (motion_not_permitted) at 0.000000 s"))
      << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  const auto cycle = history.cycle(1, false);
  ASSERT_TRUE(cycle);
  EXPECT_TRUE(cycle->result.interrupted);
  EXPECT_EQ(cycle->result.interruption, estimator::Interruption::kMotionNotPermitted);
  EXPECT_EQ(cycle->result.sim_time_s, 0.0) << "nothing moved";
  EXPECT_TRUE(cycle->result.joints.empty()) << "an interrupted cycle has no estimates";
  EXPECT_TRUE(cli_faults(path("history.db"), false).empty()) << "an interruption is no fault";
}

TEST_F(GravitasdTest, AnAbortMidCalibrationBrakesAtOnceAndIsRecordedAsInterrupted) {
  gdds::Participant p(kDomain + 2, gdds::NetworkSettings{}, "test-driver-abort");
  const std::string client_id = "aborter-" + std::to_string(::getpid());
  gdds::CommandClient client(p, client_id);
  // Six-dof: a calibration takes seconds of wall time, so the abort lands inside one.
  const auto config = write_config(
      "abort.toml", "[schedule]\ninterval = \"1h\"\n" +
                        driver_device(simulator_driver_path(), "model=six-dof; seed=3", "six-dof"));
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain + 2), "--test-mode"});
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_cycle_end(*daemon, "hand-1", 1, milliseconds(120000)))
      << daemon->stderr_text();
  expect_accepted(client, "calibrate");
  // The calibration starts at the daemon's next loop turn: until then there is nothing to abort.
  bool aborted = false;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (!aborted && Clock::now() < deadline) {
    const auto reply = client.call("abort", "hand-1", {}, "", milliseconds(5000));
    ASSERT_TRUE(reply);
    aborted = reply->accepted();
    if (!aborted) {
      EXPECT_NE(reply->reason().find("nothing to abort"), std::string::npos) << reply->reason();
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  ASSERT_TRUE(aborted) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: calibration interrupted (stop_requested)",
                           milliseconds(60000)))
      << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();

  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  const auto cycle = history.cycle(2, false);
  ASSERT_TRUE(cycle);
  EXPECT_EQ(cycle->result.status, "interrupted");
  EXPECT_EQ(cycle->result.interruption, estimator::Interruption::kStopRequested);
  EXPECT_EQ(cycle->result.interruption_reason, "aborted by '" + client_id + "'");
  EXPECT_LT(cycle->result.interrupted_at_s, 60.0) << "a whole six-dof calibration is 76 s";
  // Braked at the sample the stop was seen: no device time passed after it.
  EXPECT_EQ(cycle->result.sim_time_s, cycle->result.interrupted_at_s);
  EXPECT_TRUE(cycle->result.joints.empty());
}

}  // namespace
}  // namespace gravitas::test
