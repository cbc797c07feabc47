// Process tests of progress: a real gravitasd with the estimator publishes a cycle's progress
// while the cycle runs (its first sample long before the cycle's result), `gravitas health -f`
// prints a line per phase, and `gravitas calibrate` writes no progress to a stderr that is not
// a terminal.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

constexpr int kDomain = 217;

TEST_F(GravitasdTest, ACyclePublishesItsProgressWhileItRunsAndHealthFollowShowsIt) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-progress-live");
  gdds::CommandClient client(p, "tester-" + std::to_string(::getpid()));
  gdds::SampleReader<gravitas::msg::Progress> progress(p, gdds::Channel::kProgress);
  gdds::SampleReader<gravitas::msg::CalibrationResult> results(p,
                                                               gdds::Channel::kCalibrationResult);
  const auto config = write_config("progress.toml",
                                   "[daemon]\nrunner = \"estimator\"\n[schedule]\ninterval = "
                                   "\"1h\"\n[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n");
  const std::string domain = std::to_string(kDomain);
  auto daemon = start({"--config", config, "--domain", domain, "--test-mode"});
  ASSERT_TRUE(client.wait_for_server(milliseconds(10000))) << daemon->stderr_text();
  ASSERT_TRUE(wait_for_cycle_end(*daemon, "hand-1", 1, milliseconds(120000)))
      << daemon->stderr_text();
  auto follow = std::make_unique<ChildProcess>(
      std::vector<std::string>{gravitas_cli_path(), "health", "-f", "--domain", domain},
      std::map<std::string, std::string>{}, path("follow.txt"));
  (void)progress.take();
  (void)results.take();
  std::this_thread::sleep_for(milliseconds(1500));  // the follower discovers the daemon
  expect_accepted(client, "calibrate");

  // Every sample of cycle 2 with its arrival time, until its result.
  struct Arrival {
    Clock::time_point at;
    gravitas::msg::Progress sample;
  };
  std::vector<Arrival> arrivals;
  std::optional<gravitas::msg::CalibrationResult> result;
  Clock::time_point result_at;
  const auto deadline = Clock::now() + milliseconds(120000);
  while (!result && Clock::now() < deadline) {
    for (auto& s : progress.wait_and_take(milliseconds(20))) {
      if (s.cycle() == 2) arrivals.push_back({Clock::now(), std::move(s)});
    }
    for (auto& r : results.take()) {
      if (r.cycle() == 2) {
        result = std::move(r);
        result_at = Clock::now();
      }
    }
  }
  ASSERT_TRUE(result) << daemon->stderr_text();
  ASSERT_FALSE(arrivals.empty()) << daemon->stderr_text();
  // The first sample came at the start of the cycle, not with its end: after the cycle's
  // result less than half its wall time earlier would mean a replay after the cycle.
  const double lead_s = std::chrono::duration<double>(result_at - arrivals.front().at).count();
  EXPECT_GT(lead_s, 0.5 * result->wall_time_s())
      << "first progress " << lead_s << " s before the result of a " << result->wall_time_s()
      << " s cycle";
  std::set<std::string> phases;
  double last_time = -1.0;
  for (const auto& a : arrivals) {
    phases.insert(a.sample.phase());
    EXPECT_GE(a.sample.time_s(), last_time);  // simulated time only moves on
    last_time = a.sample.time_s();
  }
  for (const char* phase : {"gain", "backlash", "antagonism", "offset"}) {
    EXPECT_EQ(phases.count(phase), 1U) << phase;
  }

  ASSERT_TRUE(wait_for_log(*follow, "hand-1 cycle 2 calibrating offset phase"))
      << follow->stderr_text();
  const std::string followed = follow->stderr_text();
  EXPECT_NE(followed.find("hand-1 cycle 2 calibrating joint 1 gain phase "), std::string::npos)
      << followed;
  EXPECT_NE(followed.find("hand-1 cycle 2 calibrating joint 2 antagonism phase "),
            std::string::npos)
      << followed;
  // One line per phase, not per sample.
  const auto first = followed.find("calibrating joint 1 gain phase");
  EXPECT_EQ(followed.find("calibrating joint 1 gain phase", first + 1), std::string::npos)
      << followed;
  follow->signal(SIGINT);
  EXPECT_EQ(follow->wait(milliseconds(10000)), 0) << follow->stderr_text();
}

TEST_F(GravitasdTest, CalibrateWritesNoProgressWhenStderrIsNotATerminal) {
  const auto [code, output] =
      run_capture({gravitas_cli_path(), "calibrate", "--device", "two-link", "--seed", "2"},
                  milliseconds(120000));
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("converged"), std::string::npos) << output;
  EXPECT_EQ(output.find("ETA"), std::string::npos) << output;
  EXPECT_EQ(output.find('\r'), std::string::npos) << output;
}

}  // namespace
}  // namespace gravitas::test
