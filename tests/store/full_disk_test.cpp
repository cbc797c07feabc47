// A full disk, for real: PRAGMA max_page_count on the writer's own connection makes SQLite
// answer SQLITE_FULL exactly as a full file system does (the pager cannot grow the file), and
// raising it again is "space returned". No SQLite call is mocked.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "daemon/store/history_writer.hpp"
#include "daemon/store/retry_queue.hpp"
#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"
#include "tests/store/whole_cycles.hpp"

namespace gravitas::daemon::store {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

CycleRecord record_for(std::uint64_t seed) { return test::random_cycle_record(seed, 4, 300); }

// Lets the file grow by `pages` pages of 4 KiB beyond what it holds now.
void limit_growth(const HistoryReader& store, std::int64_t pages) {
  const auto now = store.connection().query_int("PRAGMA page_count", "page count");
  EXPECT_EQ(store.connection().query_int("PRAGMA max_page_count = " + std::to_string(now + pages),
                                         "limit"),
            now + pages);
}

void unlimit(const HistoryReader& store) {
  EXPECT_GT(store.connection().query_int("PRAGMA max_page_count = 4294967294", "unlimit"), 1000000);
}

TEST(StoreFullDisk, AFullFileIsATransientFullFailureAndLeavesEveryCycleWhole) {
  test::TempDir dir;
  auto store =
      HistoryWriter::open_writer(dir.file("history.db"), {.max_trace_points_per_series = 0});
  store.insert_cycle(record_for(1));
  limit_growth(store, 8);
  std::uint64_t seed = 2;
  std::optional<StoreError> full;
  for (; seed < 200 && !full; ++seed) {
    try {
      store.insert_cycle(record_for(seed));
    } catch (const StoreError& e) {
      full = e;
    }
  }
  ASSERT_TRUE(full.has_value()) << "the page limit never filled the file";
  EXPECT_EQ(full->failure(), StoreFailure::kFull) << full->what();
  EXPECT_TRUE(is_transient(full->failure()));
  EXPECT_EQ(failure_name(full->failure()), "full");
  EXPECT_NE(std::string(full->what()).find("disk is full"), std::string::npos) << full->what();
  const auto stored = store.cycle_count();
  EXPECT_EQ(stored, static_cast<std::int64_t>(seed - 2)) << "the failed cycle left rows behind";
  EXPECT_EQ(store.integrity_check(), "ok");
  EXPECT_EQ(test::torn_cycle_count(store.connection(), /*with_verdicts=*/false), 0);

  unlimit(store);  // space returns: the same connection writes again
  store.insert_cycle(record_for(seed));
  EXPECT_EQ(store.cycle_count(), stored + 1);
  EXPECT_EQ(store.integrity_check(), "ok");
}

TEST(StoreFullDisk, OtherFailuresAreNotTransient) {
  EXPECT_EQ(classify_failure(13 /* SQLITE_FULL */), StoreFailure::kFull);
  EXPECT_EQ(classify_failure(10 | (3 << 8) /* SQLITE_IOERR_WRITE */), StoreFailure::kIo);
  EXPECT_EQ(classify_failure(5 /* SQLITE_BUSY */), StoreFailure::kBusy);
  EXPECT_EQ(classify_failure(26 /* SQLITE_NOTADB */), StoreFailure::kOther);
  EXPECT_EQ(classify_failure(0 /* found by gravitas */), StoreFailure::kOther);
  EXPECT_FALSE(is_transient(StoreFailure::kOther));
}

TEST(StoreRetryQueue, WaitingCyclesAreStoredInOrderOnceSpaceReturns) {
  test::TempDir dir;
  auto store =
      HistoryWriter::open_writer(dir.file("history.db"), {.max_trace_points_per_series = 0});
  limit_growth(store, 0);
  RetryQueue<CycleRecord> queue(
      {.capacity = 8, .first_delay = milliseconds(1000), .max_delay = milliseconds(8000)});
  const auto write = [&](const CycleRecord& record) { store.insert_cycle(record); };
  auto t = Clock::time_point{} + std::chrono::hours(1);

  queue.push(record_for(1));
  auto report = queue.drain(t, write);
  EXPECT_TRUE(report.started);
  EXPECT_EQ(report.written, 0U);
  ASSERT_TRUE(queue.trouble().has_value());
  EXPECT_EQ(queue.trouble()->failure, StoreFailure::kFull);
  EXPECT_EQ(queue.next_attempt(), t + milliseconds(1000));

  // Not yet due: nothing is tried; then each failed retry doubles the delay, up to the cap.
  queue.push(record_for(2));
  EXPECT_EQ(queue.drain(t + milliseconds(999), write).written, 0U);
  EXPECT_EQ(queue.trouble()->attempts, 1U);
  std::vector<milliseconds> delays;
  for (int i = 0; i < 5; ++i) {
    t = *queue.next_attempt();
    report = queue.drain(t, write);
    EXPECT_FALSE(report.started) << "an episode starts once";
    delays.push_back(std::chrono::duration_cast<milliseconds>(*queue.next_attempt() - t));
  }
  EXPECT_EQ(delays,
            (std::vector<milliseconds>{milliseconds(2000), milliseconds(4000), milliseconds(8000),
                                       milliseconds(8000), milliseconds(8000)}));
  EXPECT_EQ(store.cycle_count(), 0);
  EXPECT_EQ(store.integrity_check(), "ok");

  unlimit(store);
  t = *queue.next_attempt();
  report = queue.drain(t, write);
  EXPECT_TRUE(report.ended);
  EXPECT_EQ(report.written, 2U);
  EXPECT_EQ(report.ended_trouble.attempts, 6U);
  EXPECT_FALSE(queue.trouble().has_value());
  EXPECT_FALSE(queue.next_attempt().has_value());
  const auto rows = store.history({});
  ASSERT_EQ(rows.size(), 8U);  // two cycles of four joints, oldest first
  EXPECT_LT(rows.front().started_unix_s, rows.back().started_unix_s);
  EXPECT_EQ(test::torn_cycle_count(store.connection(), /*with_verdicts=*/false), 0);
}

TEST(StoreRetryQueue, AFullQueueDropsTheOldestAndCountsIt) {
  RetryQueue<int> queue(
      {.capacity = 3, .first_delay = milliseconds(10), .max_delay = milliseconds(10)});
  const auto t = Clock::time_point{} + std::chrono::hours(1);
  const auto failing = [](const int&) { throw StoreError("full", 13); };
  queue.push(1);
  (void)queue.drain(t, failing);
  EXPECT_FALSE(queue.push(2));
  EXPECT_FALSE(queue.push(3));
  EXPECT_TRUE(queue.push(4));
  EXPECT_TRUE(queue.push(5));
  EXPECT_EQ(queue.size(), 3U);
  EXPECT_EQ(queue.dropped_total(), 2U);
  EXPECT_EQ(queue.trouble()->dropped, 2U);
  std::vector<int> written;
  const auto report =
      queue.drain(t + milliseconds(10), [&](const int& i) { written.push_back(i); });
  EXPECT_EQ(written, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(report.ended);
  EXPECT_EQ(report.ended_trouble.dropped, 2U);
  EXPECT_EQ(queue.dropped_total(), 2U) << "the total stays for status reports";
}

}  // namespace
}  // namespace gravitas::daemon::store
