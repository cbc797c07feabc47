// Process tests of a fleet: more joints than Fast DDS's default limits, a command flooder, the
// ROS 2 cadence of rt/diagnostics and ROS_DOMAIN_ID, a cycle timeout, two daemons seen through
// one Fast DDS Discovery Server by `gravitas health`. Real gravitasd processes on loopback, one
// DDS domain per test.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "idl/ros2_diagnostics.h"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

// More than 10 joints: Fast DDS's default resource limits (10 instances) refused the 11th
// joint's health and the daemon exited 1. The limits now follow the fleet, also after a reload.
TEST_F(GravitasdTest, AFleetOfMoreThanTenJointsRunsAndAReloadResizesTheWriters) {
  constexpr int kDomain = 211;
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-fleet");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  {
    auto daemon = start({"--runner", "synthetic", "--device", "a=six-dof", "--device", "b=six-dof",
                         "--interval", "1h", "--domain", std::to_string(kDomain)},
                        {}, "flags.log");
    const auto got = collect(health, [](const auto& all) { return keys_of(all).size() >= 12; });
    EXPECT_EQ(keys_of(got).size(), 12U) << daemon->stderr_text();
    std::this_thread::sleep_for(milliseconds(300));
    ASSERT_FALSE(daemon->wait(milliseconds(1)).has_value()) << daemon->stderr_text();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
    EXPECT_EQ(daemon->stderr_text().find("error: "), std::string::npos) << daemon->stderr_text();
  }

  // 12 joints fit the writers' first capacity (16); a reload to 30 joints needs 32.
  const auto fleet = [](int devices) {
    std::string text =
        "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"1h\"\n"
        "[synthetic]\ncycle_time = \"20ms\"\n";
    for (int d = 0; d < devices; ++d) {
      text += "[[device]]\nid = \"arm-" + std::to_string(d) + "\"\nmodel = \"six-dof\"\n";
    }
    return text;
  };
  const auto config = write_config("fleet.toml", fleet(2));
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  const auto first = collect(health, [](const auto& all) {
    return keys_of(all).count({"arm-1", 6}) > 0 && keys_of(all).count({"arm-0", 6}) > 0;
  });
  ASSERT_EQ(keys_of(first).count({"arm-1", 6}), 1U) << daemon->stderr_text();
  write_config("fleet.toml", fleet(5));
  daemon->signal(SIGHUP);
  const auto after = collect(health, [](const auto& all) {
    std::set<std::pair<std::string, int>> fleet_keys;
    for (const auto& key : keys_of(all)) {
      if (key.first.rfind("arm-", 0) == 0) fleet_keys.insert(key);
    }
    return fleet_keys.size() >= 30;
  });
  std::set<std::string> devices;
  for (const auto& key : keys_of(after)) devices.insert(key.first);
  EXPECT_EQ(devices.count("arm-4"), 1U) << daemon->stderr_text();
  // A reader that joins now gets every joint of the resized writer.
  gdds::Participant late_p(kDomain, gdds::NetworkSettings{}, "test-late");
  gdds::SampleReader<gravitas::msg::JointHealth> late(late_p, gdds::Channel::kHealth);
  EXPECT_EQ(
      keys_of(collect(late, [](const auto& all) { return keys_of(all).size() >= 30; })).size(),
      30U);
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_EQ(log.find("error: "), std::string::npos) << log;
  EXPECT_NE(log.find("DDS: writers created again for 16 device(s) and 32 joint(s)"),
            std::string::npos)
      << log;
}

// A local participant writing requests under 50 client ids with a wrong token, as fast as it
// can: a client with the token still gets every reply, promptly; so does a client that first
// appears during the flood. (With the request topic keyed by client id, the flood filled the
// daemon reader's instances and the other clients got no reply.)
TEST_F(GravitasdTest, ACommandFlooderDoesNotLockOutClientsWithTheToken) {
  constexpr int kDomain = 213;
  const auto config =
      one_synthetic_device("flood.toml", "20ms", "[commands]\ntoken = \"secret\"\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "legit-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  const auto first = client.call("get_state", "", {}, "secret", milliseconds(5000));
  ASSERT_TRUE(first.has_value()) << daemon->stderr_text();

  ChildProcess flooder({COMMAND_FLOODER_PATH, std::to_string(kDomain), "50", "15000"}, {},
                       path("flooder.log"));
  std::this_thread::sleep_for(milliseconds(1000));  // discovered and flooding
  ASSERT_FALSE(flooder.wait(milliseconds(1)).has_value()) << flooder.stderr_text();

  constexpr int kCalls = 20;
  constexpr milliseconds kInTime{2000};
  int answered = 0;
  milliseconds slowest{0};
  for (int i = 0; i < kCalls; ++i) {
    const auto t0 = Clock::now();
    const auto reply = client.call("get_state", "", {}, "secret", kInTime);
    slowest = std::max(slowest, std::chrono::duration_cast<milliseconds>(Clock::now() - t0));
    if (reply && reply->accepted()) {
      ++answered;
    }
  }
  gdds::Participant q(kDomain, gdds::NetworkSettings{}, "test-newcomer");
  gdds::CommandClient newcomer(q, "newcomer-" + std::to_string(::getpid()));
  const auto late = newcomer.call("get_state", "", {}, "secret", milliseconds(5000));

  flooder.signal(SIGTERM);
  ASSERT_EQ(flooder.wait(milliseconds(5000)), 0);
  EXPECT_EQ(answered, kCalls) << "slowest " << slowest.count() << " ms\n" << daemon->stderr_text();
  EXPECT_LT(slowest, kInTime);
  ASSERT_TRUE(late.has_value()) << daemon->stderr_text();
  EXPECT_TRUE(late->accepted()) << late->reason();
  // The flood was real, and the daemon dropped what went over its limits.
  const std::string flood_log = flooder.stderr_text();
  const auto wrote = flood_log.find("wrote ");
  ASSERT_NE(wrote, std::string::npos) << flood_log;
  EXPECT_GT(std::stoull(flood_log.substr(wrote + 6)), 1000U) << flood_log;
  ASSERT_FALSE(daemon->wait(milliseconds(1)).has_value()) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0);
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("over the unauthenticated rate limit; no reply sent"), std::string::npos)
      << log.substr(0, 4000);
  std::cout << "legit client: " << answered << " of " << kCalls << " replies, slowest "
            << slowest.count() << " ms; " << flood_log;
}

// ROS 2 aggregators mark items STALE that are quiet for long: rt/diagnostics is republished every
// second (the default) between cycles, and at once when a level changes. The daemon is given no
// --domain and its configuration names none, so it takes ROS_DOMAIN_ID's.
TEST_F(GravitasdTest, DiagnosticsAreRepublishedEverySecondAndAtOnceOnALevelChange) {
  constexpr int kDomain = 214;
  using Array = diagnostic_msgs::msg::dds_::DiagnosticArray_;
  const auto stamp_ns = [](const Array& a) {
    return static_cast<std::int64_t>(a.header().stamp().sec()) * 1000000000 +
           a.header().stamp().nanosec();
  };
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-ros");
  gdds::SampleReader<Array> diagnostics(p, gdds::Channel::kDiagnostics);
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  gdds::CommandClient client(p, "ros-" + std::to_string(::getpid()));
  const auto config = one_synthetic_device("ros.toml", "20ms");
  auto daemon =
      start({"--config", config, "--test-mode"}, {{"ROS_DOMAIN_ID", std::to_string(kDomain)}});
  // The first cycle's array, then republications of the same verdicts about once a second.
  const auto t0 = Clock::now();
  const auto arrays = collect(
      diagnostics, [](const auto& all) { return all.size() >= 4; }, milliseconds(8000));
  const auto took = std::chrono::duration_cast<milliseconds>(Clock::now() - t0);
  ASSERT_GE(arrays.size(), 4U) << daemon->stderr_text();
  EXPECT_GE(took.count(), 2000);  // 1 s apart, not a burst
  for (std::size_t i = 1; i < arrays.size(); ++i) {
    EXPECT_EQ(arrays[i].status().size(), 2U);
    EXPECT_GT(stamp_ns(arrays[i]), stamp_ns(arrays[i - 1]));
    EXPECT_EQ(arrays[i].status()[0].values()[1].value(), "1");  // still cycle 1
  }
  EXPECT_NE(daemon->stderr_text().find("DDS domain 214"), std::string::npos);

  // A stuck sensor turns joint 2 to ERROR: the array goes out with that cycle's health, stamped
  // like it, not at the next republication.
  ASSERT_TRUE(client.call("inject_fault", "hand-1", {{"kind", "sensor_stuck"}, {"joint", "2"}}, "",
                          milliseconds(5000)));
  ASSERT_TRUE(client.call("calibrate", "hand-1", {}, "", milliseconds(5000)));
  const auto errors = collect(health, [](const auto& all) {
    return std::any_of(all.begin(), all.end(), [](const auto& h) { return h.level() == 2; });
  });
  const auto error =
      std::find_if(errors.begin(), errors.end(), [](const auto& h) { return h.level() == 2; });
  ASSERT_NE(error, errors.end()) << daemon->stderr_text();
  const auto changed = collect(diagnostics, [&](const auto& all) {
    return std::any_of(all.begin(), all.end(),
                       [&](const Array& a) { return stamp_ns(a) == error->stamp_ns(); });
  });
  const auto at_once = std::find_if(changed.begin(), changed.end(), [&](const Array& a) {
    return stamp_ns(a) == error->stamp_ns();
  });
  ASSERT_NE(at_once, changed.end());
  EXPECT_EQ(at_once->status()[1].level(), 2);
  // `gravitas health` without --domain follows ROS_DOMAIN_ID too.
  const auto [code, shown] =
      run_capture({"/usr/bin/env", "ROS_DOMAIN_ID=" + std::to_string(kDomain), gravitas_cli_path(),
                   "health", "--format", "json"},
                  milliseconds(20000));
  ASSERT_EQ(code, 0) << shown;
  EXPECT_EQ(nlohmann::json::parse(shown).size(), 2U);
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();

  // A bad ROS_DOMAIN_ID is refused like a bad --domain.
  auto bad = start({"--config", config}, {{"ROS_DOMAIN_ID", "300"}}, "bad.log");
  EXPECT_EQ(bad->wait(milliseconds(5000)), 2);
  EXPECT_NE(bad->stderr_text().find("ROS_DOMAIN_ID '300'"), std::string::npos)
      << bad->stderr_text();
}

// A calibration longer than schedule.cycle_timeout is abandoned and reported while the other
// device goes on calibrating; the abandoned thread's late end is noted, nothing of it stored.
TEST_F(GravitasdTest, ACycleOverItsTimeoutIsAbandonedAndTheOtherDevicesGoOn) {
  constexpr int kDomain = 216;
  // A six-dof unit integrated at 8 steps per sample (the shipped model takes 2) calibrates for
  // several seconds in every build, a two-link one for a fraction of one.
  std::ifstream six_dof(std::string(GRAVITAS_SOURCE_DIR) + "/plant/devices/six-dof.toml");
  std::stringstream slow_model;
  slow_model << six_dof.rdbuf();
  std::string slow_text = slow_model.str();
  const auto substeps = slow_text.find("substeps = 2\n");
  ASSERT_NE(substeps, std::string::npos);
  slow_text.replace(substeps, 13, "substeps = 8\n");
  const std::string slow_file = write_config("slow-six-dof.toml", slow_text);
  const auto config = write_config("timeout.toml", R"(
[daemon]
workers = 2
[schedule]
interval = "0"
cycle_timeout = "1500ms"
[[device]]
id = "quick"
model = "two-link"
[[device]]
id = "slow"
model = ")" + slow_file + R"("
)");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  const auto count = [](const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
      ++n;
    }
    return n;
  };
  std::string log;
  const auto deadline = Clock::now() + milliseconds(60000);
  while (Clock::now() < deadline) {
    log = daemon->stderr_text();
    if (count(log, "slow: cycle 1 abandoned after") == 1 &&
        log.find("cycle 1 of slow ended after it was abandoned") != std::string::npos &&
        count(log, "quick cycle ") >= 3) {
      break;
    }
    std::this_thread::sleep_for(milliseconds(100));
  }
  const auto reported = log.find("error: slow: cycle 1 abandoned after ");
  ASSERT_NE(reported, std::string::npos) << log;
  EXPECT_NE(log.find("(schedule.cycle_timeout 1s500ms); nothing of it stored", reported),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("cycle 1 of slow ended after it was abandoned"), std::string::npos) << log;
  // Calibrations of the other device completed while the slow one overran.
  const auto abandoned_at = log.find("slow: cycle 1 abandoned after");
  ASSERT_NE(abandoned_at, std::string::npos);
  EXPECT_GE(count(log.substr(0, log.find("cycle 1 of slow ended after")), "quick cycle "), 3U)
      << log;
  EXPECT_EQ(log.find("slow cycle 1:"), std::string::npos) << log;  // never stored
  ASSERT_FALSE(daemon->wait(milliseconds(1)).has_value()) << log;
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
}

// Two daemons on one DDS domain with a Fast DDS Discovery Server on loopback (its own port),
// and `gravitas health` through the same server: 150 devices of both fleets, filtered by device
// and level, with the summary line.
TEST_F(GravitasdTest, TwoFleetsThroughOneDiscoveryServerAreSeenByOneHealthCommand) {
  constexpr int kDomain = 215;
  const std::string server = "127.0.0.1:17811";
  ChildProcess discovery(
      {"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", "17811"}, {},
      path("discovery.log"));
  const auto fleet = [&](const std::string& prefix, int devices) {
    std::string text =
        "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"1h\"\n"
        "[synthetic]\ncycle_time = \"0\"\n[dds]\ndomain = " +
        std::to_string(kDomain) + "\ndiscovery_servers = [\"" + server + "\"]\n";
    for (int d = 1; d <= devices; ++d) {
      text += "[[device]]\nid = \"" + prefix + std::to_string(d) + "\"\nmodel = \"two-link\"\n";
    }
    return write_config(prefix + "fleet.toml", text);
  };
  auto a = start({"--config", fleet("a-", 100)}, {}, "a.log");
  auto b = std::make_unique<ChildProcess>(
      std::vector<std::string>{gravitasd_path(), "--config", fleet("b-", 50), "--test-mode", "--db",
                               path("b.db")},
      std::map<std::string, std::string>{}, path("b.log"));

  // One ERROR: a stuck sensor on b-7 joint 2, through the discovery server.
  gdds::NetworkSettings through_server;
  through_server.discovery_servers = {server};
  gdds::Participant p(kDomain, through_server, "test-client");
  gdds::CommandClient client(p, "ds-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(15000))) << b->stderr_text();
  // Both daemons answer; a's "unknown device" until b's command reader is matched too (bounded).
  const auto command_b = [&](const std::string& command, std::map<std::string, std::string> args) {
    std::optional<gravitas::msg::CommandReply> reply;
    for (int attempt = 0; attempt < 20 && !(reply && reply->accepted()); ++attempt) {
      reply = client.call(command, "b-7", args, "", milliseconds(5000));
      if (!(reply && reply->accepted())) {
        std::this_thread::sleep_for(milliseconds(200));
      }
    }
    return reply && reply->accepted();
  };
  ASSERT_TRUE(command_b("inject_fault", {{"kind", "sensor_stuck"}, {"joint", "2"}}))
      << b->stderr_text();
  ASSERT_TRUE(command_b("calibrate", {}));

  const auto health = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv{gravitas_cli_path(),  "health",
                                  "--domain",           std::to_string(kDomain),
                                  "--discovery-server", server};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run_capture(argv, milliseconds(30000));
  };
  // Both fleets' first cycles and b-7's second may still be under way: retry (bounded).
  nlohmann::json all;
  const auto at_level = [&](const std::string& level) {
    return std::count_if(all.begin(), all.end(),
                         [&](const nlohmann::json& joint) { return joint.at("level") == level; });
  };
  for (int attempt = 0; attempt < 15; ++attempt) {
    const auto [code, out] = health({"--format", "json"});
    if (code == 0) {
      all = nlohmann::json::parse(out);
      if (all.size() == 300 && at_level("ERROR") == 1) {
        break;
      }
    }
    std::this_thread::sleep_for(milliseconds(300));
  }
  ASSERT_FALSE(all.is_null()) << a->stderr_text() << b->stderr_text();
  std::set<std::string> devices;
  for (const auto& joint : all) devices.insert(joint.at("device_id").get<std::string>());
  EXPECT_EQ(devices.size(), 150U);
  EXPECT_EQ(all.size(), 300U);
  EXPECT_EQ(at_level("OK"), 299);
  EXPECT_EQ(at_level("ERROR"), 1);
  const auto [errors_code, errors_out] = health({"--level", "WARN", "--format", "json"});
  ASSERT_EQ(errors_code, 0) << errors_out;
  const auto errors = nlohmann::json::parse(errors_out);
  ASSERT_EQ(errors.size(), 1U) << errors_out;
  EXPECT_EQ(errors[0].at("device_id"), "b-7");
  EXPECT_EQ(errors[0].at("joint"), 2);

  // A device filter and the table's summary line; worst first with --sort level.
  const auto [code, table] = health({"--device", "b-*", "--sort", "level"});
  ASSERT_EQ(code, 0) << table;
  EXPECT_NE(table.find("50 device(s), 100 joint(s): 99 OK, 0 WARN, 1 ERROR, 0 STALE (100 shown)"),
            std::string::npos)
      << table;
  const auto first_row = table.substr(table.find('\n') + 1);
  EXPECT_EQ(first_row.rfind("b-7 ", 0), 0U) << table;
  EXPECT_EQ(table.find("a-1 "), std::string::npos);

  // Without the discovery server the daemons are not found.
  const auto [alone, alone_out] = run_capture(
      {gravitas_cli_path(), "health", "--domain", std::to_string(kDomain)}, milliseconds(30000));
  EXPECT_EQ(alone, 1) << alone_out;

  for (auto* daemon : {a.get(), b.get()}) {
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  }
  discovery.signal(SIGTERM);
  (void)discovery.wait(milliseconds(3000));
}

}  // namespace
}  // namespace gravitas::test
