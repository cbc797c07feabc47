// Process test of `gravitas daemon VERB`: the real CLI drives a real gravitasd over Fast DDS on
// loopback (calibrate, check, inject, clear, rebaseline, state), prints refusals with their
// distinct exit code, reads the token from $GRAVITAS_COMMAND_TOKEN, and says so when no daemon
// answers.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 207;
constexpr int kTokenDomain = 208;
constexpr int kSilentDomain = 209;  // no daemon there
constexpr int kRefused = 4;         // daemon_command.hpp's kExitRefused
constexpr int kNoDaemon = 5;        // kExitNoDaemon

// {exit code, stdout and stderr} of `gravitas ARGS` with `env` added.
std::pair<int, std::string> gravitas(std::vector<std::string> args,
                                     const std::map<std::string, std::string>& env = {}) {
  args.insert(args.begin(), gravitas_cli_path());
  const std::string out =
      "/tmp/gravitas-daemon-cli-" + std::to_string(::getpid()) + "-" + args[2] + ".txt";
  ChildProcess child(args, env, out);
  const auto code = child.wait(milliseconds(20000));
  std::string text = child.stderr_text();
  ::unlink(out.c_str());
  return {code.value_or(-1), text};
}

TEST_F(GravitasdTest, DaemonVerbsDriveARunningGravitasd) {
  const auto config = one_synthetic_device("daemon-cli.toml", "20ms");
  const std::string domain = std::to_string(kDomain);
  auto daemon = start({"--config", config, "--domain", domain, "--test-mode"});
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok, worst joint")) << daemon->stderr_text();
  const std::vector<std::string> at{"--domain", domain, "--timeout", "10"};
  const auto verb = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "daemon");
    args.insert(args.end(), at.begin(), at.end());
    return gravitas(args);
  };

  // No check_interval: the schedule has no checks, the check command asks for one all the same.
  auto [code, out] = verb({"check", "hand-1"});
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("check queued for 1 device(s)"), std::string::npos) << out;
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: quick check ok (")) << daemon->stderr_text();

  std::tie(code, out) = verb({"calibrate", "hand-1"});
  EXPECT_EQ(code, 0) << out;
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 3: ok, worst joint")) << daemon->stderr_text();

  // The daemon's own refusal (joint 3 of a two-link device), its reason printed.
  std::tie(code, out) =
      verb({"inject", "hand-1", "sensor_offset", "--joint", "3", "--magnitude", "1.0"});
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("inject refused by gravitasd: malformed request: joint '3'"),
            std::string::npos)
      << out;
  std::tie(code, out) =
      verb({"inject", "hand-1", "sensor_offset", "--joint", "2", "--magnitude", "1.0"});
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("fault sensor_offset on joint 2 of hand-1"), std::string::npos) << out;
  std::tie(code, out) = verb({"check", "hand-1"});
  EXPECT_EQ(code, 0) << out;
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 4: quick check failed, failed joint(s) 2"))
      << daemon->stderr_text();
  std::tie(code, out) = verb({"clear", "hand-1"});
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("faults of hand-1 cleared"), std::string::npos) << out;

  std::tie(code, out) = verb({"rebaseline", "hand-1", "--joint", "2", "--reason", "re-seated"});
  EXPECT_EQ(code, 0) << out;
  std::tie(code, out) = verb({"rebaseline", "hand-9", "--reason", "nothing"});
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("unknown device 'hand-9'"), std::string::npos) << out;

  std::tie(code, out) = verb({"state", "hand-1", "--format", "json"});
  ASSERT_EQ(code, 0) << out;
  const auto state = nlohmann::json::parse(out);
  EXPECT_EQ(state["verb"], "state");
  EXPECT_EQ(state["command"], "get_state");
  EXPECT_EQ(state["accepted"], true);
  ASSERT_EQ(state["state"].size(), 2U) << out;
  EXPECT_EQ(state["state"][0]["device_id"], "hand-1") << out;
  std::tie(code, out) = verb({"state"});
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("hand-1"), std::string::npos) << out;

  // Between cycles there is nothing to abort: the daemon says so (an abort mid-calibration is
  // AnAbortMidCalibrationBrakesAtOnceAndIsRecordedAsInterrupted).
  std::tie(code, out) = verb({"abort", "hand-1"});
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("hand-1 runs no cycle now: nothing to abort"), std::string::npos) << out;

  // Every full calibration above was accepted: versions 1..N of hand-1's calibration, N in
  // effect. A rollback gives it N - 1; from version 1 there is nothing to roll back to.
  std::tie(code, out) = verb({"rollback", "hand-1", "--reason", "try the one before"});
  EXPECT_EQ(code, 0) << out;
  std::smatch numbers;
  ASSERT_TRUE(std::regex_search(out, numbers,
                                std::regex("hand-1: calibration version ([0-9]+) in effect \\(was "
                                           "([0-9]+); not_supported\\)")))
      << out;
  EXPECT_EQ(std::stoi(numbers[1]) + 1, std::stoi(numbers[2])) << out;
  std::tie(code, out) = verb({"rollback", "hand-1", "--version", "1"});
  EXPECT_EQ(code, 0) << out;
  std::tie(code, out) = verb({"rollback", "hand-1"});
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("version 1 is in effect and there is none before it"), std::string::npos)
      << out;
  std::tie(code, out) = verb({"rollback", "hand-1", "--version", "2", "--format", "json"});
  ASSERT_EQ(code, 0) << out;
  EXPECT_EQ(nlohmann::json::parse(out)["accepted"], true) << out;
}

TEST_F(GravitasdTest, DaemonVerbsNeedTheTokenAndTestModeAndSayWhenNoDaemonAnswers) {
  const auto config = one_synthetic_device("daemon-cli-token.toml", "20ms",
                                           "[commands]\ntoken = \"s3cret-token\"\n");
  const std::string domain = std::to_string(kTokenDomain);
  auto daemon = start({"--config", config, "--domain", domain});
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1: ok, worst joint")) << daemon->stderr_text();
  const std::vector<std::string> calibrate{"daemon", "calibrate", "hand-1", "--domain",
                                           domain,   "--timeout", "10"};
  auto [code, out] = gravitas(calibrate);
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("unauthorised: wrong or missing token"), std::string::npos) << out;
  std::tie(code, out) = gravitas(calibrate, {{"GRAVITAS_COMMAND_TOKEN", "s3cret-token"}});
  EXPECT_EQ(code, 0) << out;
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2: ok, worst joint")) << daemon->stderr_text();
  // Test-mode verbs, refused by a daemon without --test-mode even with the token.
  std::tie(code, out) = gravitas({"daemon", "clear", "hand-1", "--domain", domain, "--token",
                                  "s3cret-token", "--timeout", "10"});
  EXPECT_EQ(code, kRefused) << out;
  EXPECT_NE(out.find("only when gravitasd runs with --test-mode"), std::string::npos) << out;

  std::tie(code, out) =
      gravitas({"daemon", "state", "--domain", std::to_string(kSilentDomain), "--timeout", "0.5"});
  EXPECT_EQ(code, kNoDaemon) << out;
  EXPECT_NE(out.find("no gravitasd answered on DDS domain " + std::to_string(kSilentDomain)),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace gravitas::test
