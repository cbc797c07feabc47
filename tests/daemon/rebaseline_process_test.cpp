// Process test of the operator's re-baseline: a fault injected into a real gravitasd, detected,
// cleared, the joint re-baselined with `gravitas rebaseline`; the fault event closes with the
// reason, no alarm follows, `gravitas history` shows the mark; a restarted daemon's warm-up
// starts from the mark. Real processes, a real SQLite file, Fast DDS on loopback.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 226;
constexpr int kSilentDomain = 227;  // no daemon there

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

// The synthetic runner's healthy cycles have the model's measured spread, so diagnostics see a
// healthy unit until the fault.
TEST_F(GravitasdTest, RebaselineClosesTheFaultStartsANewBaselineAndSurvivesARestart) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-rebaseline");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  const auto config = one_synthetic_device("rebaseline.toml", "20ms");
  const auto command = [&](const std::string& name,
                           const std::map<std::string, std::string>& arguments = {}) {
    expect_accepted(client, name, arguments);
  };
  const auto cycle = [&](const ChildProcess& daemon, int n) {
    command("self_test");
    // The cycle line, logged after the level changes; not the sink's earlier "fault events" line.
    return wait_for_log(daemon, "hand-1 cycle " + std::to_string(n) + ": ok, worst joint");
  };
  const auto cli = [&](std::vector<std::string> args) {
    args.insert(args.begin(), gravitas_cli_path());
    return run_capture(args, milliseconds(20000));
  };
  const std::string domain = std::to_string(kDomain);
  {
    auto daemon = start({"--config", config, "--domain", domain, "--test-mode"});
    ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok, worst joint OK"))
        << daemon->stderr_text();
    ASSERT_TRUE(cycle(*daemon, 2)) << daemon->stderr_text();
    ASSERT_TRUE(cycle(*daemon, 3)) << daemon->stderr_text();
    EXPECT_EQ(daemon->stderr_text().find("hand-1 joint 1: OK -> "), std::string::npos)
        << daemon->stderr_text();

    command("inject_fault", {{"kind", "sensor_offset"}, {"joint", "1"}, {"magnitude", "1.0"}});
    ASSERT_TRUE(cycle(*daemon, 4)) << daemon->stderr_text();
    const std::string faulty = daemon->stderr_text();
    EXPECT_TRUE(faulty.find("hand-1 joint 1: OK -> WARN") != std::string::npos ||
                faulty.find("hand-1 joint 1: OK -> ERROR") != std::string::npos)
        << faulty;
    const auto open = cli_faults(path("history.db"), true);
    ASSERT_EQ(open.size(), 1U) << open.dump();
    EXPECT_EQ(open[0]["joint"], 1);

    command("clear_faults");
    // Refusals first: the daemon's (not a joint of hand-1, unknown device), the CLI's usage.
    EXPECT_EQ(cli({"rebaseline", "hand-1", "--joint", "3", "--domain", domain}).first, 4);
    EXPECT_EQ(cli({"rebaseline", "hand-9", "--domain", domain}).first, 4);
    EXPECT_EQ(cli({"rebaseline", "hand-1", "--joint", "0", "--domain", domain}).first, 2);
    EXPECT_EQ(cli({"rebaseline", "--domain", domain}).first, 2);
    EXPECT_EQ(cli({"rebaseline", "hand-1", "--reason", "two\nlines", "--domain", domain}).first, 2);
    EXPECT_EQ(cli_faults(path("history.db"), true).size(), 1U);
    EXPECT_EQ(
        cli({"rebaseline", "hand-1", "--domain", std::to_string(kSilentDomain), "--timeout", "1"})
            .first,
        5);

    (void)health.wait_and_take(milliseconds(10));  // drop what came before
    const auto [code, output] = cli({"rebaseline", "hand-1", "--joint", "1", "--reason",
                                     "sensor replaced", "--domain", domain});
    ASSERT_EQ(code, 0) << output << daemon->stderr_text();
    EXPECT_NE(output.find("hand-1 joint 1 re-baselined (sensor replaced): 1 open fault event(s) "
                          "closed"),
              std::string::npos)
        << output;
    // Subscribers see the closed state at once, before any new cycle.
    const auto republished = collect(health, [](const auto& all) {
      for (const auto& h : all) {
        if (h.joint() == 1 && h.message().find("re-baselined") != std::string::npos) return true;
      }
      return false;
    });
    bool seen = false;
    for (const auto& h : republished) {
      if (h.joint() == 1 && h.message().find("re-baselined (sensor replaced)") == 0) {
        seen = true;
        EXPECT_EQ(h.level(), 0) << h.message();
        EXPECT_EQ(h.cycle(), 4U);
      }
    }
    EXPECT_TRUE(seen) << daemon->stderr_text();
    EXPECT_NE(daemon->stderr_text().find("notice: hand-1 joint 1 re-baselined (sensor replaced)"),
              std::string::npos)
        << daemon->stderr_text();
    EXPECT_TRUE(cli_faults(path("history.db"), true).empty());

    for (int n = 5; n <= 9; ++n) {
      ASSERT_TRUE(cycle(*daemon, n)) << daemon->stderr_text();
      EXPECT_NE(
          daemon->stderr_text().find("hand-1 cycle " + std::to_string(n) + ": ok, worst joint OK"),
          std::string::npos)
          << daemon->stderr_text();
    }
    // One alarm in the whole run: the injected fault's.
    const std::string log = daemon->stderr_text();
    EXPECT_EQ(count_of(log, "hand-1 joint 1: OK -> "), 1U) << log;
    EXPECT_EQ(count_of(log, "hand-1 joint 2: OK -> "), 0U) << log;
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  }

  const auto check_history = [&] {
    const auto all = cli_faults(path("history.db"), false);
    ASSERT_EQ(all.size(), 1U) << all.dump();
    EXPECT_EQ(all[0]["joint"], 1);
    EXPECT_EQ(all[0]["open"], false);
    EXPECT_EQ(all[0]["cleared_reason"], "rebaseline: sensor replaced");
    EXPECT_TRUE(all[0]["cleared_cycle"].is_null()) << all[0].dump();

    const auto [code, table] = cli({"history", "--db", path("history.db")});
    ASSERT_EQ(code, 0) << table;
    const auto mark = table.find("hand-1 joint 1 re-baselined: sensor replaced");
    ASSERT_NE(mark, std::string::npos) << table;
    EXPECT_EQ(table.rfind("--- ", mark), table.rfind('\n', mark) + 1) << table;
    // In time order: cycles 1-4 (two joints each) before the mark, the later ones after it.
    EXPECT_EQ(count_of(table.substr(0, mark), "hand-1"), 8U) << table;
    const auto [json_code, json_text] =
        cli({"history", "--db", path("history.db"), "--format", "json"});
    ASSERT_EQ(json_code, 0);
    EXPECT_EQ(json_text.find("re-baselined"), std::string::npos);
  };
  check_history();

  {
    // The warm-up replays only what came after the mark: cycles 5-9.
    auto daemon =
        start({"--config", config, "--domain", domain, "--test-mode"}, {}, "restarted.log");
    ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ")) << daemon->stderr_text();
    EXPECT_NE(daemon->stderr_text().find("hand-1: diagnostics warmed up from 9 stored cycle(s) "
                                         "(5 after the last of 1 re-baseline mark(s))"),
              std::string::npos)
        << daemon->stderr_text();
    ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
    ASSERT_TRUE(cycle(*daemon, 2)) << daemon->stderr_text();
    ASSERT_TRUE(cycle(*daemon, 3)) << daemon->stderr_text();
    const std::string log = daemon->stderr_text();
    for (int n = 1; n <= 3; ++n) {
      EXPECT_NE(log.find("hand-1 cycle " + std::to_string(n) + ": ok, worst joint OK"),
                std::string::npos)
          << log;
    }
    EXPECT_EQ(log.find(": OK -> "), std::string::npos) << log;
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
  }
  check_history();
}

}  // namespace
}  // namespace gravitas::test
