// Acceptance tests that start the real gravitasd: cycles and DDS health (live and late-joining
// subscribers), SIGHUP reload, the command interface, fault events and diagnostics across a
// restart, retention and `gravitas health`. Its life cycle under systemd (notify, SIGTERM):
// lifecycle_process_test.cpp. Loopback only, one DDS domain per test.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/health_view.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "daemon/store/history_writer.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

TEST_F(GravitasdTest, RunsCyclesForAFleetAndServesLiveAndLateSubscribers) {
  constexpr int kDomain = 181;
  gdds::Participant live_p(kDomain, gdds::NetworkSettings{}, "test-live");
  gdds::SampleReader<gravitas::msg::JointHealth> live(live_p, gdds::Channel::kHealth);
  gdds::SampleReader<gravitas::msg::CalibrationResult> results(live_p,
                                                               gdds::Channel::kCalibrationResult);
  gdds::SampleReader<gravitas::msg::Progress> progress(live_p, gdds::Channel::kProgress);

  auto daemon = start({"--runner", "synthetic", "--domain", std::to_string(kDomain), "--interval",
                       "300ms", "--device", "left=two-link:5", "--device", "right=six-dof:6"});
  // Results of at least 3 cycles of each device.
  const auto got = collect(results, [](const auto& all) {
    std::map<std::string, int> per_device;
    for (const auto& r : all) {
      ++per_device[r.device_id()];
    }
    return per_device["left"] >= 3 && per_device["right"] >= 3;
  });
  std::map<std::string, std::set<std::uint64_t>> cycles;
  for (const auto& r : got) {
    cycles[r.device_id()].insert(r.cycle());
  }
  ASSERT_GE(cycles["left"].size(), 3U) << daemon->stderr_text();
  ASSERT_GE(cycles["right"].size(), 3U) << daemon->stderr_text();
  // Cycles are numbered from 1 per device; the first may predate our discovery of the daemon.
  EXPECT_GE(*cycles["left"].begin(), 1U);
  EXPECT_LE(*cycles["left"].begin(), 3U);

  // Health for every joint of every device.
  const auto health = collect(live, [](const auto& all) { return keys_of(all).size() >= 8; });
  EXPECT_EQ(keys_of(health).size(), 8U) << daemon->stderr_text();
  EXPECT_FALSE(collect(progress, [](const auto& all) { return all.size() >= 5; }).empty());

  // A subscriber that joins now receives the current state of all 8 joints at once.
  gdds::Participant late_p(kDomain, gdds::NetworkSettings{}, "test-late");
  gdds::SampleReader<gravitas::msg::JointHealth> late(late_p, gdds::Channel::kHealth);
  const auto t0 = Clock::now();
  const auto late_health = collect(late, [](const auto& all) { return keys_of(all).size() >= 8; });
  EXPECT_EQ(keys_of(late_health).size(), 8U);
  EXPECT_LT(std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count(), 5000);
  for (const auto& h : late_health) {
    EXPECT_GE(h.cycle(), 1U);
    EXPECT_EQ(h.level(), 0) << h.message();
  }

  // `gravitas health` (its implementation) prints every device and joint.
  std::ostringstream out;
  std::ostringstream err;
  std::atomic<bool> stop{false};
  gdds::HealthViewOptions view;
  view.domain_id = kDomain;
  view.format = gdds::HealthFormat::kJson;
  ASSERT_EQ(gdds::run_health_view(view, out, err, stop), 0) << err.str();
  const auto json = nlohmann::json::parse(out.str());
  EXPECT_EQ(json.size(), 8U);

  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
}

TEST_F(GravitasdTest, CyclesFlagRunsNCyclesStoresThemAndExitsZero) {
  constexpr int kDomain = 182;
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-live");
  gdds::SampleReader<gravitas::msg::CalibrationResult> results(p,
                                                               gdds::Channel::kCalibrationResult);
  auto daemon = start({"--domain", std::to_string(kDomain), "--interval", "0", "--cycles", "4",
                       "--runner", "synthetic"});
  const auto code = daemon->wait(milliseconds(20000));
  ASSERT_EQ(code, 0) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("completed 4 cycle(s) per device"), std::string::npos) << log;
  EXPECT_NE(log.find("hand-1 cycle 4: ok"), std::string::npos) << log;
  EXPECT_EQ(log.find("hand-1 cycle 5"), std::string::npos) << log;

  // The database holds exactly the 4 cycles, with a verdict per joint.
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(history.cycle_count(), 4);
  EXPECT_EQ(history.integrity_check(), "ok");
  daemon::store::VerdictFilter verdicts;
  verdicts.device_id = "hand-1";
  EXPECT_EQ(history.verdicts(verdicts).size(), 8U);
  // The cycle's settings say, by name, how it ran.
  const auto first = history.cycle(1, false);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->settings.at("method"), "default") << first->settings.dump();
  EXPECT_EQ(first->settings.at("runner"), "synthetic") << first->settings.dump();

  // `gravitas history` shows them: 4 cycles x 2 joints.
  const auto [cli_code, output] =
      run_capture({gravitas_cli_path(), "history", "--db", path("history.db"), "--format", "jsonl"},
                  milliseconds(20000));
  ASSERT_EQ(cli_code, 0) << output;
  std::set<std::int64_t> cycles;
  std::size_t rows = 0;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) {
      continue;
    }
    const auto row = nlohmann::json::parse(line);
    cycles.insert(row.at("cycle").get<std::int64_t>());
    ++rows;
  }
  EXPECT_EQ(cycles.size(), 4U) << output;
  EXPECT_EQ(rows, 8U) << output;
}

TEST_F(GravitasdTest, SighupReloadsTheDeviceList) {
  constexpr int kDomain = 186;
  const std::string base =
      "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"300ms\"\n"
      "[synthetic]\ncycle_time = \"50ms\"\n";
  const auto config =
      write_config("fleet.toml", base + "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n");
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-reload");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  ASSERT_EQ(
      keys_of(collect(health, [](const auto& all) { return keys_of(all).size() >= 2; })).size(), 2U)
      << daemon->stderr_text();

  // A broken file is refused and the daemon keeps running on the old one.
  write_config("fleet.toml", base + "[[device]]\nid = \"a\"\nmodel = \n");
  daemon->signal(SIGHUP);
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_FALSE(daemon->wait(milliseconds(1)).has_value());
  // So is a well-formed file naming a device model that does not exist.
  write_config("fleet.toml", base + "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n" +
                                 "[[device]]\nid = \"c\"\nmodel = \"no-such-model\"\n");
  daemon->signal(SIGHUP);
  std::this_thread::sleep_for(milliseconds(600));
  EXPECT_FALSE(daemon->wait(milliseconds(1)).has_value()) << daemon->stderr_text();

  write_config("fleet.toml", base + "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n" +
                                 "[[device]]\nid = \"b\"\nmodel = \"six-dof\"\n");
  daemon->signal(SIGHUP);
  const auto after = collect(health, [](const auto& all) {
    return keys_of(all).count({"b", 6}) > 0;
  });
  EXPECT_EQ(keys_of(after).count({"b", 6}), 1U) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0);
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("error: SIGHUP: configuration not reloaded"), std::string::npos) << log;
  EXPECT_NE(log.find("now supervising b"), std::string::npos) << log;
}

TEST_F(GravitasdTest, CommandsAreValidatedAndFaultInjectionNeedsTestMode) {
  constexpr int kDomain = 187;
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  const auto config = write_config("token.toml", R"(
[daemon]
runner = "synthetic"
[schedule]
interval = "1h"
[[device]]
id = "hand-1"
model = "two-link"
[commands]
token = "let-me-in"
[synthetic]
cycle_time = "50ms"
)");
  {
    auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
    ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
    auto reply = client.call("get_state", "", {}, "wrong", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_FALSE(reply->accepted());
    EXPECT_NE(reply->reason().find("unauthorised"), std::string::npos) << reply->reason();
    reply = client.call("inject_fault", "hand-1", {{"kind", "sensor_stuck"}, {"joint", "2"}},
                        "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_FALSE(reply->accepted());
    EXPECT_NE(reply->reason().find("--test-mode"), std::string::npos) << reply->reason();
    reply = client.call("launch", "", {}, "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_FALSE(reply->accepted());
    reply = client.call("get_state", "", {}, "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_TRUE(reply->accepted()) << reply->reason();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0);
  }
  // The first daemon is gone once its endpoints are unmatched; forget what it published.
  const auto gone_by = Clock::now() + milliseconds(10000);
  while (client.wait_for_server(milliseconds(0)) && Clock::now() < gone_by) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  (void)health.take();
  {
    auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--test-mode"});
    ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
    // First cycle (interval 1h: the only scheduled one) then a stuck sensor on joint 2.
    ASSERT_EQ(
        keys_of(collect(health, [](const auto& all) { return keys_of(all).size() >= 2; })).size(),
        2U);
    auto reply = client.call("inject_fault", "hand-1", {{"kind", "sensor_stuck"}, {"joint", "2"}},
                             "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_TRUE(reply->accepted()) << reply->reason();
    reply = client.call("self_test", "hand-1", {}, "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    EXPECT_TRUE(reply->accepted()) << reply->reason();
    // Samples of different instances are taken in no particular order: look for the one.
    const auto is_cycle2_joint2 = [](const gravitas::msg::JointHealth& h) {
      return h.cycle() >= 2 && h.joint() == 2;
    };
    const auto after = collect(health, [&](const auto& all) {
      return std::any_of(all.begin(), all.end(), is_cycle2_joint2);
    });
    const auto found = std::find_if(after.begin(), after.end(), is_cycle2_joint2);
    ASSERT_NE(found, after.end()) << daemon->stderr_text();
    EXPECT_EQ(found->level(), 2) << found->message() << "\n" << daemon->stderr_text();
    reply = client.call("get_state", "hand-1", {}, "let-me-in", milliseconds(5000));
    ASSERT_TRUE(reply);
    ASSERT_EQ(reply->state().size(), 2U);
    EXPECT_EQ(reply->state()[1].level(), 2);
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0);
    EXPECT_NE(daemon->stderr_text().find("warning: TEST MODE"), std::string::npos);
  }
}

TEST_F(GravitasdTest, FaultEventsFollowTheVerdictsAndSurviveARestart) {
  constexpr int kDomain = 221;
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  const auto config = one_synthetic_device("faults.toml", "50ms");
  const auto command = [&](const std::string& name,
                           const std::map<std::string, std::string>& arguments = {}) {
    expect_accepted(client, name, arguments);
  };
  {
    auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--test-mode"});
    ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok")) << daemon->stderr_text();
    EXPECT_TRUE(cli_faults(path("history.db"), false).empty());

    command("inject_fault", {{"kind", "sensor_stuck"}, {"joint", "2"}});
    command("self_test");
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: failed")) << daemon->stderr_text();
    // Read while the daemon runs: the event was committed with the cycle.
    auto open = cli_faults(path("history.db"), true);
    ASSERT_EQ(open.size(), 1U) << open.dump();
    EXPECT_EQ(open[0]["device_id"], "hand-1");
    EXPECT_EQ(open[0]["joint"], 2);
    EXPECT_EQ(open[0]["kind"], "sensor_stuck");
    EXPECT_EQ(open[0]["severity"], "ERROR");
    EXPECT_EQ(open[0]["open"], true);
    EXPECT_EQ(open[0]["opened_cycle"], 2);
    EXPECT_GT(open[0]["confidence"].get<double>(), 0.5);
    EXPECT_NE(open[0]["evidence"].dump().find("self-test failed"), std::string::npos)
        << open[0].dump();

    command("clear_faults");
    command("self_test");
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 3: ok")) << daemon->stderr_text();
    EXPECT_TRUE(cli_faults(path("history.db"), true).empty());
    auto all = cli_faults(path("history.db"), false);
    ASSERT_EQ(all.size(), 1U) << all.dump();
    EXPECT_EQ(all[0]["cleared_cycle"], 3);

    // Open again, then stop the daemon with the event open.
    command("inject_fault", {{"kind", "sensor_stuck"}, {"joint", "2"}});
    command("self_test");
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 4: failed")) << daemon->stderr_text();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  }
  auto open = cli_faults(path("history.db"), true);
  ASSERT_EQ(open.size(), 1U) << open.dump();
  EXPECT_EQ(open[0]["opened_cycle"], 4);
  {
    // A restarted daemon has no injected fault: its first, healthy cycle clears the event it
    // continued (a daemon that did not read it back would leave it open for ever).
    auto daemon =
        start({"--config", config, "--domain", std::to_string(kDomain)}, {}, "restarted.log");
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok")) << daemon->stderr_text();
    EXPECT_NE(daemon->stderr_text().find("continuing 1 open fault event(s)"), std::string::npos)
        << daemon->stderr_text();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  }
  EXPECT_TRUE(cli_faults(path("history.db"), true).empty());
  const auto all = cli_faults(path("history.db"), false);
  ASSERT_EQ(all.size(), 2U) << all.dump();
  EXPECT_EQ(all[1]["opened_cycle"], 4);
  EXPECT_EQ(all[1]["cleared_cycle"], 5);
}

TEST_F(GravitasdTest, DiagnosticsContinueFromTheStoredHistoryAfterARestart) {
  constexpr int kDomain = 222;
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  const auto config = one_synthetic_device("warm.toml", "20ms");
  {
    // More cycles than the 20-cycle baseline of the drift detector.
    auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--interval", "0",
                         "--cycles", "24"});
    ASSERT_EQ(daemon->wait(milliseconds(30000)), 0) << daemon->stderr_text();
    EXPECT_EQ(daemon->stderr_text().find("warmed up"), std::string::npos);
  }
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--test-mode"}, {},
                      "restarted.log");
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok")) << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find(
                "hand-1: diagnostics warmed up from 24 stored cycle(s); baseline ready on 2 of 2 "
                "joint(s)"),
            std::string::npos)
      << daemon->stderr_text();
  // A 1 % gain step on joint 1 in the second cycle after the restart: only a detector that
  // already has its baseline can see it (a fresh one is still learning and says OK).
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  const auto reply = client.call("inject_fault", "hand-1",
                                 {{"kind", "sensor_gain"}, {"joint", "1"}, {"magnitude", "0.01"}},
                                 "", milliseconds(5000));
  ASSERT_TRUE(reply);
  ASSERT_TRUE(reply->accepted()) << reply->reason();
  ASSERT_TRUE(client.call("self_test", "hand-1", {}, "", milliseconds(5000)));
  ASSERT_TRUE(wait_for_cycle_end(*daemon, "hand-1", 2)) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("hand-1 joint 1: OK -> ERROR: parameter drift"), std::string::npos) << log;
  EXPECT_EQ(log.find("learning baseline"), std::string::npos) << log;
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  const auto open = cli_faults(path("history.db"), true);
  ASSERT_EQ(open.size(), 1U) << open.dump();
  EXPECT_EQ(open[0]["joint"], 1);
  EXPECT_EQ(open[0]["severity"], "ERROR");
}

TEST_F(GravitasdTest, RetentionPrunesOldTracesInTheBackground) {
  constexpr int kDomain = 223;
  const double now_unix_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const auto old_cycle = [&](double age_days) {
    daemon::store::CycleRecord record;
    record.device_id = "archive";
    record.started_unix_s = now_unix_s - age_days * 86400.0;
    record.ended_unix_s = record.started_unix_s + 1.0;
    record.result.device = "two-link";
    record.result.method = "default";
    record.result.status = "ok";
    estimator::JointResult joint;
    joint.joint = 1;
    joint.status = estimator::JointStatus::kConverged;
    joint.gain_deg_per_v = -7.6;
    joint.offset_deg = -17.5;
    record.result.joints.push_back(joint);
    for (int i = 0; i < 10; ++i) {
      estimator::TracePoint point;
      point.time_s = i;
      point.joint = 1;
      point.phase = "gain";
      point.parameters = {1.0, 2.0};
      record.result.trace.push_back(point);
    }
    return record;
  };
  daemon::store::CycleId ancient = 0;
  daemon::store::CycleId recent = 0;
  {
    auto writer = daemon::store::HistoryWriter::open_writer(path("history.db"));
    ancient = writer.insert_cycle(old_cycle(100.0));
    recent = writer.insert_cycle(old_cycle(10.0));
  }
  const auto config = one_synthetic_device("retention.toml", "50ms",
                                           "[storage]\nretention_interval = \"1h\"\n"
                                           "trace_max_age_days = 30\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(wait_for_log(*daemon, "retention: dropped 1 trace(s) (10 points)"))
      << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok")) << daemon->stderr_text();
  {
    auto reader = daemon::store::HistoryReader::open_reader(path("history.db"));
    const auto pruned = reader.cycle(ancient);
    ASSERT_TRUE(pruned);
    EXPECT_TRUE(pruned->trace_dropped);
    EXPECT_TRUE(pruned->result.trace.empty());
    EXPECT_EQ(pruned->result.joints.size(), 1U);  // results stay
    const auto kept = reader.cycle(recent);
    ASSERT_TRUE(kept);
    EXPECT_FALSE(kept->trace_dropped);
    EXPECT_EQ(kept->result.trace.size(), 10U);
    const auto own = reader.cycle(recent + 1);
    ASSERT_TRUE(own);
    EXPECT_EQ(own->device_id, "hand-1");
    EXPECT_FALSE(own->trace_dropped);
  }
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
}

TEST_F(GravitasdTest, BadConfigurationExitsNonZeroWithAMessage) {
  const auto config = write_config("bad.toml", "[schedule]\ninterval = \"soon\"\n");
  auto daemon = start({"--config", config});
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 2);
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("error: gravitasd: "), std::string::npos) << log;
  EXPECT_NE(log.find("schedule.interval"), std::string::npos) << log;

  auto bad_domain = start({"--domain", "999"});
  EXPECT_EQ(bad_domain->wait(milliseconds(5000)), 2);
  EXPECT_NE(bad_domain->stderr_text().find("0..232"), std::string::npos);
}

TEST_F(GravitasdTest, HealthFollowPrintsChangesAndStaleWhenTheDaemonDies) {
  constexpr int kDomain = 192;
  auto daemon =
      start({"--runner", "synthetic", "--domain", std::to_string(kDomain), "--interval", "500ms"});
  std::ostringstream out;
  std::ostringstream err;
  std::atomic<bool> stop{false};
  gdds::HealthViewOptions view;
  view.domain_id = kDomain;
  view.follow = true;
  view.format = gdds::HealthFormat::kJson;
  int code = -1;
  // `out` is only read after the view's thread has been joined.
  std::thread viewer([&] { code = gdds::run_health_view(view, out, err, stop); });
  std::this_thread::sleep_for(milliseconds(2500));
  daemon->signal(SIGKILL);  // no goodbye: readers must notice by themselves
  std::this_thread::sleep_for(milliseconds(5000));
  stop.store(true);
  viewer.join();
  EXPECT_EQ(code, 0) << err.str();
  std::map<std::string, int> levels;
  std::set<int> stale_joints;
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);) {
    const auto joint = nlohmann::json::parse(line);
    ++levels[joint.at("level").get<std::string>()];
    if (joint.at("level") == "STALE") {
      stale_joints.insert(joint.at("joint").get<int>());
    }
  }
  EXPECT_GE(levels["OK"], 4) << out.str();  // several cycles' changes, one line each
  EXPECT_EQ(stale_joints, (std::set<int>{1, 2})) << out.str();
}

TEST_F(GravitasdTest, HealthCommandOfTheCliShowsEveryJoint) {
  constexpr int kDomain = 193;
  auto daemon =
      start({"--runner", "synthetic", "--domain", std::to_string(kDomain), "--interval", "1h"});
  std::pair<int, std::string> shown{-1, ""};
  // The first cycle may still run: retry until it published (bounded).
  for (int attempt = 0; attempt < 10 && shown.first != 0; ++attempt) {
    shown = run_capture(
        {gravitas_cli_path(), "health", "--domain", std::to_string(kDomain), "--format", "json"},
        milliseconds(20000));
  }
  ASSERT_EQ(shown.first, 0) << shown.second << daemon->stderr_text();
  const auto health = nlohmann::json::parse(shown.second);
  ASSERT_EQ(health.size(), 2U) << shown.second;
  EXPECT_EQ(health[0].at("device_id"), "hand-1");
  const auto [bad_code, bad_output] =
      run_capture({gravitas_cli_path(), "health", "--format", "yaml"}, milliseconds(20000));
  EXPECT_NE(bad_code, 0) << bad_output;
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0);
}

TEST_F(GravitasdTest, HealthViewSaysSoWhenNoDaemonRuns) {
  std::ostringstream out;
  std::ostringstream err;
  std::atomic<bool> stop{false};
  gdds::HealthViewOptions view;
  view.domain_id = 188;
  view.discovery_timeout = milliseconds(800);
  EXPECT_EQ(gdds::run_health_view(view, out, err, stop), 1);
  EXPECT_NE(err.str().find("no health received on DDS domain 188"), std::string::npos);
  EXPECT_EQ(gdds::parse_health_format("json"), gdds::HealthFormat::kJson);
  EXPECT_THROW((void)gdds::parse_health_format("yaml"), std::invalid_argument);
  EXPECT_EQ(gdds::parse_level("warn"), diagnostics::Level::kWarn);
  EXPECT_THROW((void)gdds::parse_level("fine"), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::test
