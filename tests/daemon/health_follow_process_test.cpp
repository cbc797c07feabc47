// `gravitas health -f` against the real daemon: every follow line carries the time it was seen,
// and when the daemon dies each joint is reported STALE once, with its last real verdict.
#include <signal.h>

#include <regex>
#include <sstream>

#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

bool wait_for_count(const ChildProcess& child, const std::string& needle, std::size_t count,
                    milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (count_of(child.stderr_text(), needle) >= count) return true;
    std::this_thread::sleep_for(milliseconds(50));
  }
  return count_of(child.stderr_text(), needle) >= count;
}

TEST_F(GravitasdTest, HealthFollowReportsStaleOnceWithTimes) {
  constexpr int kDomain = 157;
  auto daemon = start(
      {"--config", one_synthetic_device("one.toml", "100ms"), "--domain", std::to_string(kDomain)});
  // The follower's stdout and stderr go to one file.
  ChildProcess follow({gravitas_cli_path(), "health", "-f", "--domain", std::to_string(kDomain)},
                      {}, path("follow.txt"));
  // Both joints' verdicts (progress lines of the running cycle come before them).
  ASSERT_TRUE(wait_for_count(follow, " OK ", 2, milliseconds(30000)))
      << follow.stderr_text() << daemon->stderr_text();
  // A crash: liveliness is lost after its 3 s lease, and the writer unmatches when the
  // participant's lease ends some 10 s later; each of these events used to mark the rows again.
  daemon->signal(SIGKILL);
  EXPECT_FALSE(daemon->wait(milliseconds(5000)).has_value());
  EXPECT_EQ(daemon->killed_by(), SIGKILL);
  ASSERT_TRUE(wait_for_count(follow, "daemon not alive", 2, milliseconds(20000)))
      << follow.stderr_text();
  EXPECT_FALSE(wait_for_count(follow, "daemon not alive", 3, milliseconds(15000)))
      << follow.stderr_text();
  follow.signal(SIGINT);
  ASSERT_EQ(follow.wait(milliseconds(5000)), 0) << follow.stderr_text();

  const std::string text = follow.stderr_text();
  EXPECT_EQ(count_of(text, "daemon not alive"), 2U) << text;  // once per joint
  EXPECT_EQ(count_of(text, "last verdict: daemon not alive"), 0U) << text;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("TIME", 0), 0U) << text;
  const std::regex timed("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z hand-1 .*");
  std::size_t stale = 0;
  while (std::getline(lines, line)) {
    EXPECT_TRUE(std::regex_match(line, timed)) << line;
    stale += line.find(" STALE ") != std::string::npos ? 1U : 0U;
  }
  EXPECT_EQ(stale, 2U) << text;
}

}  // namespace
}  // namespace gravitas::test
