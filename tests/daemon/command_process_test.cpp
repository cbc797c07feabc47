// The command path of the real gravitasd, against senders it should not trust: without an
// authority only get_state is answered; what a sender chooses reaches the log only as a bounded,
// escaped excerpt, at a bounded rate, with the count of what was left out.

#include <algorithm>
#include <sstream>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/participant.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

TEST_F(GravitasdTest, CommandsWithoutAnAuthorityOnlyGetStateIsAnswered) {
  constexpr int kDomain = 141;
  const auto config = one_synthetic_device("open.toml", "20ms");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "anyone-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1:")) << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("only get_state is answered"), std::string::npos)
      << daemon->stderr_text();

  for (const char* name : {"calibrate", "self_test"}) {
    const auto reply = client.call(name, "hand-1", {}, "", milliseconds(5000));
    ASSERT_TRUE(reply) << daemon->stderr_text();
    EXPECT_FALSE(reply->accepted()) << name;
    EXPECT_NE(reply->reason().find("unauthorised: " + std::string(name) + " changes state"),
              std::string::npos)
        << reply->reason();
  }
  const auto rebaseline = client.call("rebaseline", "hand-1", {}, "", milliseconds(5000));
  ASSERT_TRUE(rebaseline);
  EXPECT_FALSE(rebaseline->accepted());
  const auto state = client.call("get_state", "", {}, "", milliseconds(5000));
  ASSERT_TRUE(state);
  EXPECT_TRUE(state->accepted()) << state->reason();
  EXPECT_EQ(state->state().size(), 2U);
  // Nothing ran: the refused calibrate and self_test queued no cycle.
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(daemon->stderr_text().find("hand-1 cycle 2:"), std::string::npos)
      << daemon->stderr_text();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
}

TEST_F(GravitasdTest, CommandTextIsLoggedAsABoundedEscapedExcerptAtABoundedRate) {
  constexpr int kDomain = 142;
  const auto config = one_synthetic_device("hostile.toml", "20ms");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  // The client id, too, is the sender's choice: a terminal title escape and a carriage return.
  gdds::CommandClient client(p, "evil\r\x1b]0;pwned\a-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();

  const std::string hostile = "\x1b[2J\r" + std::string(1 << 20, 'A');
  const auto first = client.call(hostile, "", {}, "", milliseconds(10000));
  ASSERT_TRUE(first) << daemon->stderr_text().substr(0, 4000);
  EXPECT_FALSE(first->accepted());
  EXPECT_LT(first->reason().size(), 400U);

  // More refusals than the budget holds (10 lines at once, then 1 a second), each answered.
  constexpr int kRefusals = 30;
  const auto t0 = Clock::now();
  for (int i = 0; i < kRefusals; ++i) {
    const auto reply = client.call("launch-" + std::to_string(i), "", {}, "", milliseconds(5000));
    ASSERT_TRUE(reply) << i;
    EXPECT_FALSE(reply->accepted());
  }
  const auto elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  // After a second the budget has room again; this line says how many were left out.
  std::this_thread::sleep_for(milliseconds(1100));
  ASSERT_TRUE(client.call("launch-last", "", {}, "", milliseconds(5000)));
  ASSERT_TRUE(wait_for_log(*daemon, "launch-last")) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0);

  const std::string log = daemon->stderr_text();
  EXPECT_EQ(log.find('\x1b'), std::string::npos) << "an ESC reached the log";
  EXPECT_EQ(log.find('\r'), std::string::npos) << "a CR reached the log";
  EXPECT_EQ(log.find('\a'), std::string::npos) << "a BEL reached the log";
  std::istringstream lines(log);
  std::string line;
  int refused_lines = 0;
  std::size_t longest = 0;
  while (std::getline(lines, line)) {
    longest = std::max(longest, line.size());
    refused_lines += line.find("refused: malformed request: unknown command") != std::string::npos;
  }
  EXPECT_LT(longest, 1000U);
  EXPECT_NE(log.find("\\x1b[2J\\x0dAAAA"), std::string::npos) << log.substr(0, 2000);
  EXPECT_NE(log.find("...(" + std::to_string(hostile.size()) + " bytes)"), std::string::npos);
  EXPECT_NE(log.find("evil\\x0d\\x1b]0;pwned\\x07-"), std::string::npos) << log.substr(0, 2000);
  // 10 at once, 1 a second while the refusals went on, 1 after the pause.
  const int budget = 10 + static_cast<int>(elapsed_s) + 2;
  EXPECT_LE(refused_lines, budget) << "over " << elapsed_s << " s\n" << log;
  EXPECT_LT(refused_lines, kRefusals + 2) << log;
  EXPECT_NE(log.find("request line(s) not logged (over 1 line(s) a second)"), std::string::npos)
      << log;
}

// The estimator runner applies an injected fault to the plant at the next cycle, where a
// magnitude outside the plant's range threw and ended the daemon (exit 2). The command refuses
// them now; a fault inside the range still runs.
TEST_F(GravitasdTest, FaultMagnitudesThePlantRefusesAreRefusedAndTheDaemonRunsOn) {
  constexpr int kDomain = 145;
  auto daemon = start({"--runner", "estimator", "--domain", std::to_string(kDomain), "--interval",
                       "1h", "--test-mode"});
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-client");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1:", milliseconds(60000)))
      << daemon->stderr_text();
  for (const auto& [kind, magnitude] : {std::pair<const char*, const char*>{"sensor_gain", "-1"},
                                        {"motor_torque", "1"},
                                        {"tendon_stiffness", "1"}}) {
    const auto reply = client.call("inject_fault", "hand-1",
                                   {{"kind", kind}, {"joint", "1"}, {"magnitude", magnitude}}, "",
                                   milliseconds(5000));
    ASSERT_TRUE(reply) << daemon->stderr_text();
    EXPECT_FALSE(reply->accepted()) << kind << " " << magnitude;
    EXPECT_NE(reply->reason().find("is out of range"), std::string::npos) << reply->reason();
  }
  const auto inside = client.call("inject_fault", "hand-1",
                                  {{"kind", "motor_torque"}, {"joint", "1"}, {"magnitude", "0.2"}},
                                  "", milliseconds(5000));
  ASSERT_TRUE(inside);
  EXPECT_TRUE(inside->accepted()) << inside->reason();
  ASSERT_TRUE(client.call("calibrate", "hand-1", {}, "", milliseconds(5000)));
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2:", milliseconds(60000)))
      << daemon->stderr_text();
  EXPECT_FALSE(daemon->wait(milliseconds(1)).has_value()) << daemon->stderr_text();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0) << daemon->stderr_text();
}

}  // namespace
}  // namespace gravitas::test
