// The cycle pool: bounded concurrency, outcomes handed back, overdue cycles abandoned while the
// others go on; the jittered schedule.

#include "daemon/service/cycle_pool.hpp"

#include <gtest/gtest.h>
#include <poll.h>

#include <atomic>
#include <set>
#include <thread>

namespace gravitas::daemon::service {
namespace {

using std::chrono::milliseconds;

// Returns a result after `work`, or nullopt as soon as a stop is requested; `ignore_stop`
// models a calibration that cannot be interrupted.
class SleepyRunner : public CycleRunner {
 public:
  SleepyRunner(milliseconds work, bool ignore_stop) : work_(work), ignore_stop_(ignore_stop) {}
  std::optional<estimator::CalibrationResult> run(std::uint64_t /*cycle*/,
                                                  const std::stop_token& stop,
                                                  const ProgressFn& /*progress*/) override {
    const auto end = std::chrono::steady_clock::now() + work_;
    while (std::chrono::steady_clock::now() < end) {
      if (stop.stop_requested() && !ignore_stop_) {
        return std::nullopt;
      }
      std::this_thread::sleep_for(milliseconds(2));
    }
    estimator::CalibrationResult result;
    result.status = "ok";
    return result;
  }
  std::string inject_fault(const plant::FaultSpec& /*fault*/) override { return {}; }
  void clear_faults() override {}

 private:
  milliseconds work_;
  bool ignore_stop_;
};

std::vector<FinishedCycle> wait_finished(CyclePool& pool, std::size_t count) {
  std::vector<FinishedCycle> all;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (all.size() < count && std::chrono::steady_clock::now() < deadline) {
    pollfd fd{pool.fd(), POLLIN, 0};
    ::poll(&fd, 1, 50);
    for (auto& done : pool.take_finished()) {
      all.push_back(std::move(done));
    }
  }
  return all;
}

TEST(CyclePool, RunsAtMostItsSizeAndHandsBackEveryOutcome) {
  CyclePool pool(2);
  EXPECT_EQ(pool.size(), 2U);
  EXPECT_GE(CyclePool(0).size(), 1U);  // one per core
  pool.start("a", 1, std::make_shared<SleepyRunner>(milliseconds(30), false), nullptr);
  EXPECT_FALSE(pool.full());
  pool.start("b", 1, std::make_shared<SleepyRunner>(milliseconds(30), false), nullptr);
  EXPECT_TRUE(pool.full());
  const auto done = wait_finished(pool, 2);
  ASSERT_EQ(done.size(), 2U);
  std::set<std::string> devices;
  for (const auto& d : done) {
    devices.insert(d.device_id);
    EXPECT_FALSE(d.abandoned);
    ASSERT_TRUE(d.outcome.result.has_value());
    EXPECT_EQ(d.outcome.result->status, "ok");
  }
  EXPECT_EQ(devices, (std::set<std::string>{"a", "b"}));
  EXPECT_TRUE(pool.idle());
}

TEST(CyclePool, AnOverdueCycleIsAbandonedAndTheOthersGoOn) {
  CyclePool pool(2);
  const auto t0 = CyclePool::Clock::now();
  pool.start("hung", 1, std::make_shared<SleepyRunner>(milliseconds(400), true), nullptr);
  pool.start("quick", 1, std::make_shared<SleepyRunner>(milliseconds(10), false), nullptr);
  EXPECT_TRUE(pool.abandon_overdue(t0, milliseconds(200)).empty());
  ASSERT_TRUE(pool.next_timeout(milliseconds(200)).has_value());
  const auto overdue = pool.abandon_overdue(t0 + milliseconds(250), milliseconds(200));
  ASSERT_EQ(overdue.size(), 2U);  // both started before t0 + 50 ms
  // Start again: the abandoned thread no longer counts against the pool's size.
  EXPECT_FALSE(pool.full());
  pool.start("next", 1, std::make_shared<SleepyRunner>(milliseconds(10), false), nullptr);
  const auto done = wait_finished(pool, 3);
  ASSERT_EQ(done.size(), 3U);
  for (const auto& d : done) {
    EXPECT_EQ(d.abandoned, d.device_id != "next") << d.device_id;
  }
  EXPECT_TRUE(pool.idle());
}

TEST(CyclePool, StopAllWaitsForTheCyclesThatStop) {
  CyclePool pool(2);
  pool.start("a", 1, std::make_shared<SleepyRunner>(milliseconds(5000), false), nullptr);
  std::vector<FinishedCycle> ended;
  EXPECT_TRUE(pool.stop_all(CyclePool::Clock::now() + milliseconds(1000), ended));
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_FALSE(ended[0].outcome.result.has_value());

  pool.start("stubborn", 1, std::make_shared<SleepyRunner>(milliseconds(300), true), nullptr);
  ended.clear();
  EXPECT_FALSE(pool.stop_all(CyclePool::Clock::now() + milliseconds(50), ended));
  EXPECT_TRUE(ended.empty());
}

TEST(Schedule, JitterSpreadsTheStartsAroundTheInterval) {
  const milliseconds interval(10000);
  EXPECT_EQ(jittered_interval(interval, 0.0, "a", 1), interval);
  EXPECT_EQ(jittered_interval(milliseconds(0), 0.1, "a", 1), milliseconds(0));
  EXPECT_EQ(jittered_interval(interval, 0.1, "a", 7), jittered_interval(interval, 0.1, "a", 7));
  double sum = 0.0;
  std::set<std::int64_t> distinct;
  constexpr int kSamples = 2000;
  for (int i = 0; i < kSamples; ++i) {
    const auto next = jittered_interval(interval, 0.1, "hand-" + std::to_string(i % 200),
                                        static_cast<std::uint64_t>(i / 200 + 1));
    EXPECT_GE(next, milliseconds(9000));
    EXPECT_LE(next, milliseconds(11000));
    sum += static_cast<double>(next.count());
    distinct.insert(next.count());
  }
  EXPECT_NEAR(sum / kSamples, 10000.0, 50.0);  // +/- 1000 ms uniform: sd of the mean 13 ms
  EXPECT_GT(distinct.size(), 1000U);           // not in lock-step
}

}  // namespace
}  // namespace gravitas::daemon::service
