// Acceptance tests of gravitasd's life cycle as systemd sees it: sd_notify over a real
// NOTIFY_SOCKET (ready, watchdog, stopping), SIGTERM in the middle of a cycle, of an estimator
// calibration and between cycles, and a hung daemon noticed by its subscribers. Loopback only,
// one DDS domain per test.

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <random>
#include <thread>

#include "daemon/dds/sample_reader.hpp"
#include "daemon/store/history_writer.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

// SIGTERM, then exit 0 within 1 s (systemd's stop expectations for the unit).
void expect_sigterm_exits_zero_within_one_second(ChildProcess& daemon) {
  const auto t0 = Clock::now();
  daemon.signal(SIGTERM);
  const auto code = daemon.wait(milliseconds(3000));
  const auto took = std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count();
  ASSERT_EQ(code, 0) << daemon.stderr_text();
  EXPECT_LT(took, 1000);
}

class NotifySocket {
 public:
  explicit NotifySocket(std::string path) : path_(std::move(path)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path_.copy(addr.sun_path, sizeof addr.sun_path - 1);
    ::unlink(path_.c_str());
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      throw std::runtime_error("bind " + path_);
    }
    timeval tv{0, 50000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~NotifySocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  // Datagrams received within `timeout` (stops early once `until` is in one).
  std::vector<std::string> receive(milliseconds timeout, const std::string& until = "") {
    std::vector<std::string> out;
    const auto deadline = Clock::now() + timeout;
    char buffer[4096];
    while (Clock::now() < deadline) {
      const auto n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n > 0) {
        out.emplace_back(buffer, static_cast<std::size_t>(n));
        if (!until.empty() && out.back().find(until) != std::string::npos) {
          break;
        }
      }
    }
    return out;
  }

 private:
  std::string path_;
  int fd_;
};

std::size_t count_with(const std::vector<std::string>& messages, const std::string& needle) {
  std::size_t n = 0;
  for (const auto& m : messages) {
    n += m.find(needle) != std::string::npos ? 1U : 0U;
  }
  return n;
}

TEST_F(GravitasdTest, NotifiesReadyWatchdogAndStopping) {
  NotifySocket socket(path("notify.sock"));
  auto daemon = start({"--runner", "synthetic", "--domain", "183", "--interval", "1s"},
                      {{"NOTIFY_SOCKET", path("notify.sock")}, {"WATCHDOG_USEC", "200000"}});
  const auto first = socket.receive(milliseconds(10000), "READY=1");
  ASSERT_EQ(count_with(first, "READY=1"), 1U) << daemon->stderr_text();
  EXPECT_EQ(count_with(first, "STATUS=ready"), 1U);
  // Half of 200 ms: about 10 keep-alives in 1 s; ask for at least 5.
  const auto during = socket.receive(milliseconds(1000));
  EXPECT_GE(count_with(during, "WATCHDOG=1"), 5U);
  daemon->signal(SIGTERM);
  const auto last = socket.receive(milliseconds(3000), "STOPPING=1");
  EXPECT_EQ(count_with(last, "STOPPING=1"), 1U);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0) << daemon->stderr_text();
}

TEST_F(GravitasdTest, NoWatchdogWithoutWatchdogUsec) {
  NotifySocket socket(path("notify.sock"));
  auto daemon =
      start({"--runner", "synthetic", "--domain", "184"}, {{"NOTIFY_SOCKET", path("notify.sock")}});
  ASSERT_EQ(count_with(socket.receive(milliseconds(10000), "READY=1"), "READY=1"), 1U);
  EXPECT_EQ(count_with(socket.receive(milliseconds(600)), "WATCHDOG=1"), 0U);
  daemon->signal(SIGINT);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0);
}

TEST_F(GravitasdTest, SigtermMidCycleExitsZeroWithinOneSecondAndStoresNothingOfIt) {
  constexpr int kDomain = 185;
  const auto config = write_config("slow.toml", R"(
[daemon]
runner = "synthetic"
[schedule]
interval = "0"
[[device]]
id = "slow"
model = "two-link"
[synthetic]
cycle_time = "10s"
)");
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-progress");
  gdds::SampleReader<gravitas::msg::Progress> progress(p, gdds::Channel::kProgress);
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  // The cycle is running once its progress stream arrives.
  ASSERT_FALSE(collect(progress, [](const auto& all) { return all.size() >= 3; }).empty())
      << daemon->stderr_text();
  expect_sigterm_exits_zero_within_one_second(*daemon);
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("abandoned at stop; nothing of it stored"), std::string::npos) << log;
  EXPECT_EQ(log.find("slow cycle 1:"), std::string::npos) << log;
  // The database is intact and holds no half cycle.
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(history.integrity_check(), "ok");
  EXPECT_EQ(history.cycle_count(), 0);
  EXPECT_TRUE(history.verdicts({}).empty());
}

TEST_F(GravitasdTest, SigtermDuringAnEstimatorCalibrationExitsZeroWithinOneSecond) {
  // The real runner: the estimator calibrating the simulated two-link stops at its next sample
  // and the daemon stores nothing of the cycle.
  NotifySocket socket(path("notify.sock"));
  auto daemon = start({"--runner", "estimator", "--domain", "191", "--interval", "0"},
                      {{"NOTIFY_SOCKET", path("notify.sock")}});
  ASSERT_EQ(count_with(socket.receive(milliseconds(10000), "READY=1"), "READY=1"), 1U)
      << daemon->stderr_text();
  std::this_thread::sleep_for(milliseconds(30));  // the first cycle starts right after READY
  expect_sigterm_exits_zero_within_one_second(*daemon);
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(history.integrity_check(), "ok");
  const std::string log = daemon->stderr_text();
  // Either the calibration finished before the signal (and was stored whole) or it was dropped.
  const bool completed = log.find("hand-1 cycle 1:") != std::string::npos;
  EXPECT_EQ(history.cycle_count(), completed ? 1 : 0) << log;
}

TEST_F(GravitasdTest, SigtermDuringASixDofCalibrationStopsTheEstimatorAndExitsCleanly) {
  // A six-dof calibration takes seconds of CPU: the signal lands inside it. The estimator sees
  // the stop at its next sample, so the daemon exits through its normal shutdown (DDS entities
  // deleted, store closed), not through the last-resort exit for a cycle that would not stop.
  NotifySocket socket(path("notify.sock"));
  auto daemon = start(
      {"--runner", "estimator", "--domain", "197", "--interval", "0", "--device", "arm=six-dof"},
      {{"NOTIFY_SOCKET", path("notify.sock")}});
  ASSERT_EQ(count_with(socket.receive(milliseconds(10000), "READY=1"), "READY=1"), 1U)
      << daemon->stderr_text();
  std::this_thread::sleep_for(milliseconds(200));
  expect_sigterm_exits_zero_within_one_second(*daemon);
  const std::string log = daemon->stderr_text();
  EXPECT_EQ(log.find("did not stop within"), std::string::npos) << log;
  EXPECT_NE(log.find("abandoned at stop; nothing of it stored"), std::string::npos) << log;
  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  EXPECT_EQ(history.integrity_check(), "ok");
  EXPECT_EQ(history.cycle_count(), 0) << log;
}

TEST_F(GravitasdTest, SigtermBetweenCyclesKeepsEveryCompletedCycle) {
  const auto config = write_config("cycles.toml", R"(
[daemon]
runner = "synthetic"
[schedule]
interval = "0"
[[device]]
id = "d"
model = "two-link"
[synthetic]
cycle_time = "120ms"
)");
  // Seeded stop times, so that some land mid-cycle and some between cycles.
  const std::uint64_t seed = 77;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> delay_ms(200, 900);
  std::int64_t stored_before = 0;
  for (int run = 0; run < 3; ++run) {
    auto daemon = start({"--config", config, "--domain", std::to_string(189)});
    const int delay = delay_ms(random);
    std::this_thread::sleep_for(milliseconds(delay));
    const auto t0 = Clock::now();
    daemon->signal(SIGTERM);
    ASSERT_EQ(daemon->wait(milliseconds(3000)), 0) << "seed " << seed << " run " << run;
    EXPECT_LT(std::chrono::duration_cast<milliseconds>(Clock::now() - t0),
              child_budget(milliseconds(1000)))
        << "seed " << seed << " run " << run;
    const std::string log = daemon->stderr_text();
    // One line per completed cycle: "d cycle <n>: <status>, worst joint ...".
    std::size_t completed = 0;
    for (auto at = log.find(", worst joint "); at != std::string::npos;
         at = log.find(", worst joint ", at + 1)) {
      ++completed;
    }
    // Every cycle the log reports as completed is in the database, nothing else is.
    auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
    EXPECT_EQ(history.integrity_check(), "ok");
    EXPECT_EQ(history.cycle_count() - stored_before, static_cast<std::int64_t>(completed))
        << "seed " << seed << " run " << run << " delay " << delay << "\n"
        << log;
    stored_before = history.cycle_count();
  }
}

TEST_F(GravitasdTest, SubscribersNoticeAHungDaemon) {
  constexpr int kDomain = 190;
  gdds::TopicSettings settings;
  settings.liveliness_lease = milliseconds(1000);
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-liveliness");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth, settings);
  const auto config = write_config("lease.toml", R"(
[daemon]
runner = "synthetic"
[schedule]
interval = "1h"
[[device]]
id = "d"
model = "two-link"
[dds]
liveliness_lease = "1s"
[synthetic]
cycle_time = "20ms"
)");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain)});
  ASSERT_EQ(collect(health, [](const auto& all) { return all.size() >= 2; }).size(), 2U)
      << daemon->stderr_text();
  // Alive while idle between cycles: the main loop keeps asserting liveliness.
  const auto idle_until = Clock::now() + milliseconds(2500);
  while (Clock::now() < idle_until) {
    health.wait_and_take(milliseconds(100));
    const auto events = health.events();
    ASSERT_FALSE(events.liveliness_changed && events.alive_writers == 0)
        << "liveliness lost while the daemon was idle";
  }
  // Frozen (as a hung main loop would be): readers see it dead within about the lease.
  daemon->signal(SIGSTOP);
  const auto t0 = Clock::now();
  bool lost = false;
  while (!lost && Clock::now() - t0 < milliseconds(5000)) {
    health.wait_and_take(milliseconds(100));
    const auto events = health.events();
    lost = events.liveliness_changed && events.alive_writers == 0;
  }
  const auto took = std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count();
  daemon->signal(SIGCONT);
  EXPECT_TRUE(lost);
  EXPECT_LT(took, 2500);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(3000)), 0);
}

}  // namespace
}  // namespace gravitas::test
