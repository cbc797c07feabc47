// Process tests of calibration versions: the real gravitasd hands each accepted calibration to
// the device's driver (the simulator plugin writes what it got to a file, as a device would to
// its EEPROM) and publishes it on gravitas/active_calibration; a rollback restores an earlier
// version on the device, on DDS and in the store; a restarted daemon publishes the version in
// effect from its store before any cycle; a version the driver refuses and a calibration that
// fails its checks never become the device's. Real processes, a real SQLite file, Fast DDS on
// loopback.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon/dds/command_client.hpp"
#include "daemon/store/calibration_versions.hpp"
#include "daemon/store/history_reader.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 146;

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

using Active = gravitas::msg::ActiveCalibration;

// The first sample of `version` (skipping older ones), or nullopt after `timeout`.
std::optional<Active> wait_for_version(gdds::SampleReader<Active>& reader, std::uint64_t version,
                                       const std::string& activation,
                                       milliseconds timeout = milliseconds(30000)) {
  std::optional<Active> found;
  (void)collect(
      reader,
      [&](const std::vector<Active>& all) {
        for (const auto& s : all) {
          if (s.version() == version && s.activation() == activation) found = s;
        }
        return found.has_value();
      },
      timeout);
  return found;
}

gravitas::msg::CommandReply call(gdds::CommandClient& client, const std::string& command,
                                 const std::map<std::string, std::string>& arguments = {}) {
  const auto reply = client.call(command, "hand-1", arguments, "", milliseconds(5000));
  EXPECT_TRUE(reply) << command;
  return reply.value_or(gravitas::msg::CommandReply{});
}

TEST_F(GravitasdTest, AcceptedCalibrationsGoToTheDriverAndARollbackRestoresTheVersionBefore) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-active-calibration");
  gdds::SampleReader<Active> active(p, gdds::Channel::kActiveCalibration);
  gdds::CommandClient client(p, "roller-" + std::to_string(::getpid()));
  const std::string eeprom = path("eeprom.txt");
  const auto device = [&](const std::string& applied_file) {
    return "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\ndriver = \"" +
           simulator_driver_path() + "\"\ndriver_config = \"model=two-link; seed=11; " +
           "applied_file=" + applied_file + "\"\n";
  };
  const auto config =
      write_config("apply.toml", "[schedule]\ninterval = \"1h\"\n" + device(eeprom));
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--test-mode"});
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();

  const auto v1 = wait_for_version(active, 1, "calibration");
  ASSERT_TRUE(v1) << daemon->stderr_text();
  EXPECT_EQ(v1->applied(), "applied");
  EXPECT_NE(file_text(eeprom).find("version 1\n"), std::string::npos) << file_text(eeprom);

  ASSERT_TRUE(call(client, "calibrate").accepted());
  const auto v2 = wait_for_version(active, 2, "calibration");
  ASSERT_TRUE(v2) << daemon->stderr_text();
  EXPECT_EQ(v2->device_id(), "hand-1");
  EXPECT_EQ(v2->cycle(), 2U);
  ASSERT_EQ(v2->joints().size(), 2U);
  for (const auto& joint : v2->joints()) {
    EXPECT_EQ(joint.status(), "converged");
    EXPECT_TRUE(std::isfinite(joint.gain_deg_per_v())) << joint.joint();
    EXPECT_LT(joint.gain_ci95_low_deg_per_v(), joint.gain_deg_per_v());
  }
  EXPECT_FALSE(v2->gravity_model().empty());
  EXPECT_NE(v2->joints()[0].gain_deg_per_v(), v1->joints()[0].gain_deg_per_v())
      << "two calibrations of a noisy device differ";
  EXPECT_NE(file_text(eeprom).find("version 2\n"), std::string::npos) << file_text(eeprom);

  // Back to the version before the active one, on the device and on DDS.
  auto reply = call(client, "rollback", {{"reason", "gain looks wrong"}});
  ASSERT_TRUE(reply.accepted()) << reply.reason();
  EXPECT_NE(reply.reason().find("version 1 in effect"), std::string::npos) << reply.reason();
  const auto back = wait_for_version(active, 1, "rollback");
  ASSERT_TRUE(back) << daemon->stderr_text();
  EXPECT_EQ(back->reason(), "gain looks wrong");
  EXPECT_EQ(back->joints()[0].gain_deg_per_v(), v1->joints()[0].gain_deg_per_v())
      << "the device gets exactly what it had";
  // The store keeps times as Unix seconds in a double: microseconds survive, not nanoseconds.
  EXPECT_LT(std::llabs(back->calibrated_ns() - v1->calibrated_ns()), 1000) << "the same cycle";
  EXPECT_NE(file_text(eeprom).find("version 1\n"), std::string::npos) << file_text(eeprom);

  reply = call(client, "rollback");
  EXPECT_FALSE(reply.accepted());
  EXPECT_NE(reply.reason().find("version 1 is in effect and there is none before it"),
            std::string::npos)
      << reply.reason();
  reply = call(client, "rollback", {{"version", "9"}});
  EXPECT_FALSE(reply.accepted());
  EXPECT_NE(reply.reason().find("no version 9 (versions 1..2)"), std::string::npos)
      << reply.reason();
  reply = call(client, "rollback", {{"version", "two"}});
  EXPECT_FALSE(reply.accepted());
  EXPECT_NE(reply.reason().find("is not a calibration version"), std::string::npos)
      << reply.reason();
  reply = call(client, "rollback", {{"version", "2"}});
  ASSERT_TRUE(reply.accepted()) << reply.reason();
  ASSERT_TRUE(wait_for_version(active, 2, "rollback")) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();

  {
    auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
    const auto handovers = daemon::store::calibration_handovers(history, "hand-1");
    ASSERT_EQ(handovers.size(), 4U);
    EXPECT_EQ(handovers[2].version, 1U);
    EXPECT_EQ(handovers[2].activation, daemon::calibration::Activation::kRollback);
    EXPECT_EQ(handovers[2].reason, "gain looks wrong");
    const auto in_effect = daemon::store::active_calibration(history, "hand-1");
    ASSERT_TRUE(in_effect);
    EXPECT_EQ(in_effect->calibration.version, 2U);
  }
  // The operator's view of the same: `gravitas versions`, every hand-over and the one in effect
  // at a time (just before the first rollback: version 2).
  const auto versions = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv{gravitas_cli_path(), "versions", "--db",
                                  path("history.db"),  "--format", "json"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto [code, output] = run_capture(argv, milliseconds(20000));
    EXPECT_EQ(code, 0) << output;
    return nlohmann::json::parse(output.empty() ? "[]" : output);
  };
  const auto all = versions({});
  ASSERT_EQ(all.size(), 4U) << all.dump();
  EXPECT_EQ(all[2]["activation"], "rollback") << all.dump();
  EXPECT_EQ(all[2]["reason"], "gain looks wrong");
  EXPECT_EQ(all[3]["in_effect"], true);
  EXPECT_EQ(all[1]["in_effect_until"], all[2]["handed_at"]);
  EXPECT_EQ(all[0]["joints"].size(), 2U);
  const double first_rollback = all[2]["handed_unix_s"].get<double>();
  char at[64];
  std::snprintf(at, sizeof at, "@%.6f", first_rollback - 0.001);
  const auto then = versions({"--at", at, "--device", "hand-1"});
  ASSERT_EQ(then.size(), 1U) << then.dump();
  EXPECT_EQ(then[0]["version"], 2) << then.dump();

  // Restarted outside its maintenance window, so no cycle runs, on a device that lost what it
  // was given (its file deleted): the version in effect goes to it again before any cycle.
  fs::remove(eeprom);
  const auto wiped_config =
      write_config("wiped.toml", "[schedule]\ninterval = \"1h\"\nwindow = \"" +
                                     window_in_two_hours() + "\"\n" + device(eeprom));
  daemon = start({"--config", wiped_config, "--domain", std::to_string(kDomain), "--test-mode"}, {},
                 "wiped.log");
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1: calibration version 2 given to the device again"))
      << daemon->stderr_text();
  EXPECT_NE(file_text(eeprom).find("version 2\n"), std::string::npos) << file_text(eeprom);
  EXPECT_EQ(daemon->stderr_text().find("hand-1 cycle 1:"), std::string::npos);
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();

  // Again outside the window: the version in effect is on DDS from the store. The device's
  // storage is gone: giving it again fails, the next version is refused and 2 stays.
  gdds::SampleReader<Active> late(p, gdds::Channel::kActiveCalibration);
  const auto restart_config = write_config(
      "restart.toml", "[schedule]\ninterval = \"1h\"\nwindow = \"" + window_in_two_hours() +
                          "\"\n" + device(path("gone/eeprom.txt")));
  daemon = start({"--config", restart_config, "--domain", std::to_string(kDomain), "--test-mode"},
                 {}, "restart.log");
  const auto restored = wait_for_version(late, 2, "rollback");
  ASSERT_TRUE(restored) << daemon->stderr_text();
  EXPECT_EQ(daemon->stderr_text().find("hand-1 cycle 1:"), std::string::npos)
      << "published before any cycle";
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1: the driver refused calibration version 2 at start"))
      << daemon->stderr_text();
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(call(client, "calibrate").accepted());
  EXPECT_TRUE(wait_for_log(*daemon,
                           "hand-1 cycle 1: the driver refused calibration version 3; version 2 "
                           "stays in effect"))
      << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(daemon::store::last_version(history, "hand-1"), 3U);
  const auto in_effect = daemon::store::active_calibration(history, "hand-1");
  ASSERT_TRUE(in_effect);
  EXPECT_EQ(in_effect->calibration.version, 2U);
  EXPECT_EQ(daemon::store::calibration_handovers(history, "hand-1").back().applied,
            daemon::calibration::ApplyStatus::kFailed);
}

TEST_F(GravitasdTest, ACalibrationThatFailsItsChecksIsNeverGivenToTheDevice) {
  gdds::Participant p(kDomain + 1, gdds::NetworkSettings{}, "test-refused-calibration");
  gdds::SampleReader<Active> active(p, gdds::Channel::kActiveCalibration);
  gdds::CommandClient client(p, "breaker-" + std::to_string(::getpid()));
  const auto config = write_config("builtin.toml",
                                   "[schedule]\ninterval = \"1h\"\n[[device]]\nid = \"hand-1\"\n"
                                   "model = \"two-link\"\nseed = 5\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain + 1), "--test-mode"});
  const auto v1 = wait_for_version(active, 1, "calibration");
  ASSERT_TRUE(v1) << daemon->stderr_text();
  EXPECT_EQ(v1->applied(), "not_supported") << "the built-in simulator keeps no calibration";
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  auto reply = call(client, "inject_fault", {{"kind", "tendon_break"}, {"joint", "1"}});
  ASSERT_TRUE(reply.accepted()) << reply.reason();
  ASSERT_TRUE(call(client, "calibrate").accepted());
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: calibration not given to the device: "))
      << daemon->stderr_text();
  EXPECT_TRUE(wait_for_log(*daemon, "version 1 stays in effect")) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(20000)), 0) << daemon->stderr_text();
  EXPECT_TRUE(active.take().empty()) << "no other version published";
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(daemon::store::last_version(history, "hand-1"), 1U);
  const auto in_effect = daemon::store::active_calibration(history, "hand-1");
  ASSERT_TRUE(in_effect);
  EXPECT_EQ(in_effect->calibration.version, 1U);
}

}  // namespace
}  // namespace gravitas::test
