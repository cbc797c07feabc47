// Bad input against the real gravitasd: input files of unbounded size and out-of-range durations
// end it at start (exit 2) with a message naming the file or flag; a device that fails its
// validation (added by SIGHUP) or its cycle while the daemon runs is that device's ERROR, and
// the other device and the daemon go on. Loopback only, one DDS domain per test.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

std::string two_link_with(const std::string& from, const std::string& to) {
  std::ifstream in(std::string(GRAVITAS_SOURCE_DIR) + "/plant/devices/two-link.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST_F(GravitasdTest, UnboundedFilesAndOutOfRangeValuesEndTheStartWithTheirName) {
  const auto expect_exit_2 = [&](std::vector<std::string> args,
                                 const std::vector<std::string>& needles) {
    args.insert(args.end(), {"--domain", "232"});
    auto daemon = start(args);
    EXPECT_EQ(daemon->wait(milliseconds(10000)), 2) << daemon->stderr_text();
    const std::string log = daemon->stderr_text();
    for (const auto& needle : needles) {
      EXPECT_NE(log.find(needle), std::string::npos) << "expected '" << needle << "' in\n" << log;
    }
  };
  expect_exit_2({"--config", "/dev/zero"},
                {"error: gravitasd: config file '/dev/zero'", "is not a regular file"});
  expect_exit_2(
      {"--device", "/dev/zero"},
      {"error: gravitasd: device hand-1: device file '/dev/zero'", "is not a regular file"});
  expect_exit_2({"--interval", "200000h"}, {"--interval", "maximum of 168h (7 days)"});
  std::string sum;
  for (int i = 0; i < 1200; ++i) sum += "2147483647h";
  expect_exit_2({"--interval", sum}, {"--interval", "maximum of 168h"});
  expect_exit_2({"--interval", "10"}, {"--interval", "a unit is missing after 10", "e.g. 10s"});
  const std::string slow = path("slow.toml");
  std::ofstream(slow) << two_link_with("period_s = 0.001", "period_s = 0.1");
  expect_exit_2({"--device", "left=" + slow},
                {"device left: " + slow, "'period_s' is 0.1 s", "[0.0001, 0.002]"});
}

TEST_F(GravitasdTest, ABadDeviceAddedBySighupIsThatDevicesErrorAndTheOtherGoesOn) {
  constexpr int kDomain = 231;
  const std::string base =
      "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"300ms\"\n"
      "[synthetic]\ncycle_time = \"50ms\"\n[[device]]\nid = \"a\"\nmodel = \"two-link\"\n";
  const auto config = write_config("fleet.toml", base);
  const std::string device_file = path("tiny-period.toml");
  std::ofstream(device_file) << two_link_with("period_s = 0.001", "period_s = 1e-6");
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-bad-device");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  ASSERT_FALSE(collect(health, [](const auto& all) { return !all.empty(); }).empty())
      << daemon->stderr_text();

  write_config("fleet.toml", base + "[[device]]\nid = \"c\"\nmodel = \"" + device_file + "\"\n");
  daemon->signal(SIGHUP);
  std::uint64_t a_cycle_at_error = 0;
  const auto error = collect(health, [&](const auto& all) {
    for (const auto& h : all) {
      if (h.device_id() == "a") a_cycle_at_error = std::max(a_cycle_at_error, h.cycle());
      if (h.device_id() == "c") return true;
    }
    return false;
  });
  const auto c =
      std::find_if(error.begin(), error.end(), [](const auto& h) { return h.device_id() == "c"; });
  ASSERT_NE(c, error.end()) << daemon->stderr_text();
  EXPECT_EQ(c->joint(), 0);  // its joints are not known: the device as a whole
  EXPECT_EQ(c->level(), 2) << c->message();
  EXPECT_NE(c->message().find(device_file), std::string::npos) << c->message();
  EXPECT_NE(c->message().find("'period_s' is 1e-06 s"), std::string::npos) << c->message();

  // The other device goes on, and so does the daemon.
  const auto later = collect(health, [&](const auto& all) {
    for (const auto& h : all) {
      if (h.device_id() == "a" && h.cycle() >= a_cycle_at_error + 2) return true;
    }
    return false;
  });
  EXPECT_TRUE(std::any_of(later.begin(), later.end(), [&](const auto& h) {
    return h.device_id() == "a" && h.cycle() >= a_cycle_at_error + 2;
  })) << daemon->stderr_text();
  EXPECT_FALSE(daemon->wait(milliseconds(1)).has_value()) << daemon->stderr_text();

  // Once its file is fixed, a reload sets the device up.
  std::ofstream(device_file) << two_link_with("name = \"two-link\"", "name = \"fixed\"");
  daemon->signal(SIGHUP);
  const auto fixed = collect(health, [](const auto& all) {
    return std::any_of(all.begin(), all.end(), [](const auto& h) {
      return h.device_id() == "c" && h.joint() == 2 && h.level() < 2;
    });
  });
  EXPECT_TRUE(std::any_of(fixed.begin(), fixed.end(), [](const auto& h) {
    return h.device_id() == "c" && h.joint() == 2;
  })) << daemon->stderr_text();

  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("error: device c (model " + device_file + ") cannot be supervised: "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("now supervising c"), std::string::npos) << log;
}

// Without --config gravitasd reads the build's default file when it exists (the package's
// /etc/gravitas/gravitasd.toml); --help names it, and a --config file is read instead of it.
TEST_F(GravitasdTest, HelpNamesTheDefaultConfigFileAndConfigIsReadInsteadOfIt) {
  const auto [code, help] = run_capture({gravitasd_path(), "--help"}, milliseconds(10000));
  EXPECT_EQ(code, 0) << help;
  EXPECT_NE(help.find(GRAVITAS_TEST_DEFAULT_CONFIG_PATH), std::string::npos) << help;
  const std::string broken = path("broken.toml");
  std::ofstream(broken) << "[daemon]\nrunner = \"estimator\"\nno_such_key = 1\n";
  auto daemon = start({"--config", broken, "--domain", "232"});
  EXPECT_EQ(daemon->wait(milliseconds(10000)), 2) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find(broken), std::string::npos) << log;
  EXPECT_NE(log.find("no_such_key"), std::string::npos) << log;
  EXPECT_EQ(log.find(GRAVITAS_TEST_DEFAULT_CONFIG_PATH), std::string::npos) << log;
}

}  // namespace
}  // namespace gravitas::test
