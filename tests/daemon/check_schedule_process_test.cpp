// Process test of the quick check between full calibrations: a real gravitasd with the estimator
// runner calibrates a simulated two-link, checks it (passes), gets a sensor-gain fault on joint 1,
// checks again (fails on joint 1) and calibrates at once without being asked. The history file
// holds each cycle with its kind; the check's outcome per joint; the drift statistics only the
// calibrations. Real processes, a real SQLite file, Fast DDS on loopback.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "daemon/dds/command_client.hpp"
#include "daemon/store/history_reader.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 204;

TEST_F(GravitasdTest, AQuickCheckOnAFaultedJointTriggersAFullCalibration) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-check-schedule");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  // Checks every 10 min between daily calibrations: in this test only commands and a failed
  // check start cycles after the first.
  const auto config = write_config("check.toml",
                                   "[schedule]\ncalibration_interval = \"24h\"\n"
                                   "check_interval = \"10min\"\n"
                                   "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\nseed = 7\n");
  const auto command = [&](const std::string& name,
                           const std::map<std::string, std::string>& arguments = {}) {
    expect_accepted(client, name, arguments);
  };
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--test-mode"});
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok, worst joint", milliseconds(60000)))
      << daemon->stderr_text();

  // self_test runs the cycle due: a check, the calibration being fresh.
  command("self_test");
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: quick check ok (", milliseconds(60000)))
      << daemon->stderr_text();

  command("inject_fault", {{"kind", "sensor_gain"}, {"joint", "1"}, {"magnitude", "0.02"}});
  command("self_test");
  ASSERT_TRUE(wait_for_log(*daemon,
                           "hand-1 cycle 3: quick check failed, failed joint(s) 1 (gain_changed); "
                           "full calibration next",
                           milliseconds(60000)))
      << daemon->stderr_text();
  // No command: the failed check scheduled it.
  ASSERT_TRUE(wait_for_cycle_end(*daemon, "hand-1", 4, milliseconds(60000)))
      << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("hand-1 joint 1: OK -> WARN"), std::string::npos)
      << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_EQ(log.find("hand-1 cycle 4: quick check"), std::string::npos) << log;
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();

  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  const std::vector<daemon::store::CycleKind> kinds{
      daemon::store::CycleKind::kCalibration, daemon::store::CycleKind::kCheck,
      daemon::store::CycleKind::kCheck, daemon::store::CycleKind::kCalibration};
  for (daemon::store::CycleId id = 1; id <= 4; ++id) {
    const auto cycle = history.cycle(id, false);
    ASSERT_TRUE(cycle) << id;
    EXPECT_EQ(cycle->kind, kinds[static_cast<std::size_t>(id - 1)]) << id;
    EXPECT_EQ(cycle->settings.at("daemon_cycle"), id);
    if (cycle->kind == daemon::store::CycleKind::kCheck) {
      EXPECT_TRUE(cycle->result.joints.empty()) << id;
      ASSERT_EQ(cycle->check_joints.size(), 2U) << cycle->check_joints.dump();
    }
  }
  const auto passed = history.cycle(2, false)->check_joints;
  EXPECT_EQ(passed[0].at("passed"), true) << passed.dump();
  const auto failed = history.cycle(3, false)->check_joints;
  EXPECT_EQ(failed[0].at("passed"), false) << failed.dump();
  EXPECT_EQ(failed[0].at("cause"), "gain_changed") << failed.dump();
  EXPECT_EQ(failed[1].at("passed"), true) << failed.dump();
  EXPECT_EQ(history.cycle(3, false)->result.status, "failed");
  // The calibration after the fault measured the new gain: 2 % off the first one's.
  const double before = history.cycle(1, false)->result.joints.at(0).gain_deg_per_v;
  const double after = history.cycle(4, false)->result.joints.at(0).gain_deg_per_v;
  EXPECT_NEAR(after / before - 1.0, 0.02, 0.005) << before << " " << after;

  // Trends and drift read joint results: the calibrations' only.
  daemon::store::HistoryFilter filter;
  filter.joint = 1;
  const auto rows = history.history(filter);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].cycle, 1);
  EXPECT_EQ(rows[1].cycle, 4);
}

// The synthetic runner's check fails on a fault that arrived since its last calibration and
// passes again once a calibration has seen it.
TEST_F(GravitasdTest, SyntheticChecksFailOnANewFaultAndPassOnceCalibrated) {
  constexpr int kSyntheticDomain = 205;
  gdds::Participant p(kSyntheticDomain, gdds::NetworkSettings{}, "test-check-synthetic");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  const auto config = write_config("synthetic.toml",
                                   "[daemon]\nrunner = \"synthetic\"\n[schedule]\n"
                                   "interval = \"24h\"\ncheck_interval = \"10min\"\n"
                                   "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n"
                                   "[synthetic]\ncycle_time = \"20ms\"\n");
  const auto command = [&](const std::string& name,
                           const std::map<std::string, std::string>& arguments = {}) {
    expect_accepted(client, name, arguments);
  };
  auto daemon =
      start({"--config", config, "--domain", std::to_string(kSyntheticDomain), "--test-mode"});
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok, worst joint")) << daemon->stderr_text();
  command("self_test");
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: quick check ok (")) << daemon->stderr_text();
  command("inject_fault", {{"kind", "sensor_offset"}, {"joint", "2"}, {"magnitude", "1.0"}});
  command("self_test");
  ASSERT_TRUE(wait_for_log(*daemon,
                           "hand-1 cycle 3: quick check failed, failed joint(s) 2 "
                           "(offset_changed); full calibration next"))
      << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 4: ok, worst joint")) << daemon->stderr_text();
  command("self_test");
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 5: quick check ok (")) << daemon->stderr_text();
  // calibrate always starts a full calibration.
  command("calibrate");
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 6: ok, worst joint")) << daemon->stderr_text();
}

// schedule.window restricts scheduled full calibrations to the maintenance window; a calibrate
// command runs one at once all the same. The window is placed two hours from now (local time).
TEST_F(GravitasdTest, OutsideTheMaintenanceWindowOnlyACommandCalibrates) {
  const std::string window = window_in_two_hours();
  gdds::Participant p(195, gdds::NetworkSettings{}, "test-window");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  const auto config =
      write_config("window.toml",
                   "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"1h\"\n"
                   "window = \"" +
                       window +
                       "\"\n[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n"
                       "[synthetic]\ncycle_time = \"50ms\"\n[commands]\ntoken = \"t0ken\"\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(195)});
  ASSERT_TRUE(wait_for_log(*daemon, "full calibration waits for the maintenance window " + window))
      << daemon->stderr_text();
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(daemon->stderr_text().find("hand-1 cycle 1:"), std::string::npos)
      << daemon->stderr_text();
  const auto reply = client.call("calibrate", "hand-1", {}, "t0ken", milliseconds(5000));
  ASSERT_TRUE(reply);
  EXPECT_TRUE(reply->accepted()) << reply->reason();
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok")) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();
}

}  // namespace
}  // namespace gravitas::test
