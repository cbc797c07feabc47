// Retention: what is deleted, what is kept, and that it runs beside a writer without failing it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <ctime>
#include <thread>

#include "daemon/store/history_writer.hpp"
#include "daemon/store/retention_worker.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

constexpr double kDay = 86400.0;
constexpr double kNow = 1.8e9;

TEST(StoreRetention, DropsOldTracesAndKeepsResults) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  // 100 days of cycles, 4 a day, 60 trace points each.
  (void)test::fill_history(store, {.cycles = 400,
                                   .first_start_unix_s = kNow - 100 * kDay,
                                   .step_s = kDay / 4,
                                   .trace_points = 60});
  const auto report = store.apply_retention({.trace_max_age_days = 30.0}, kNow);
  EXPECT_EQ(report.traces_dropped, 280);
  EXPECT_EQ(report.trace_points_deleted, 280 * 60);
  EXPECT_EQ(report.cycles_deleted, 0);
  EXPECT_EQ(store.cycle_count(), 400);
  EXPECT_EQ(store.history({}).size(), 800U);
  EXPECT_TRUE(store.cycle(1)->trace_dropped);
  EXPECT_TRUE(store.cycle(1)->result.trace.empty());
  EXPECT_EQ(store.cycle(1)->result.joints.size(), 2U);
  EXPECT_FALSE(store.cycle(400)->trace_dropped);
  EXPECT_EQ(store.cycle(400)->result.trace.size(), 60U);
  const auto again = store.apply_retention({.trace_max_age_days = 30.0}, kNow);
  EXPECT_EQ(again.traces_dropped, 0);
  EXPECT_EQ(store.integrity_check(), "ok");
}

TEST(StoreRetention, OptionalCycleAndVerdictLimitsKeepFaultEvents) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  const auto first = test::fill_history(
      store, {.cycles = 40, .first_start_unix_s = kNow - 40 * kDay, .step_s = kDay});
  (void)store.insert_verdict(
      {.device_id = "two-link", .cycle = 1, .time_unix_s = kNow - 39 * kDay, .joint = 1});
  (void)store.insert_verdict(
      {.device_id = "two-link", .cycle = first, .time_unix_s = kNow - kDay, .joint = 1});
  const auto fault = store.open_fault({.device_id = "two-link",
                                       .joint = 1,
                                       .kind = "sensor_offset",
                                       .opened_unix_s = kNow - 39 * kDay,
                                       .opened_cycle = 1});
  const auto report = store.apply_retention({.trace_max_age_days = std::nullopt,
                                             .verdict_max_age_days = 10.0,
                                             .cycle_max_age_days = 20.0,
                                             .batch_size = 3},
                                            kNow);
  EXPECT_EQ(report.cycles_deleted, 20);
  EXPECT_EQ(report.verdicts_deleted, 1);
  EXPECT_GT(report.batches, 7);
  EXPECT_EQ(store.cycle_count(), 20);
  EXPECT_EQ(store.history({}).size(), 40U);
  const auto faults = store.faults({});
  ASSERT_EQ(faults.size(), 1U);
  EXPECT_EQ(faults[0].id, fault);
  EXPECT_FALSE(faults[0].opened_cycle.has_value());  // its cycle is gone, the event stays
  EXPECT_EQ(store.verdicts({}).size(), 1U);
  EXPECT_EQ(store.connection().query_int("SELECT count(*) FROM pragma_foreign_key_check", "t"), 0);
  EXPECT_THROW((void)store.apply_retention({.trace_max_age_days = -1.0}, kNow),
               std::invalid_argument);
}

TEST(StoreRetention, BackgroundWorkerNeverFailsAConcurrentWriter) {
  test::TempDir dir;
  const auto path = dir.file("h.db");
  // The worker uses the real clock.
  const double now = static_cast<double>(std::time(nullptr));
  {
    auto store = HistoryWriter::open_writer(path);
    (void)test::fill_history(store, {.cycles = 800,
                                     .first_start_unix_s = now - 200 * kDay,
                                     .step_s = 3600.0 * 3,
                                     .trace_points = 100,
                                     .cycles_per_transaction = 200});
  }
  // The daemon's writer is a separate process, as in production.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int code = 0;
    try {
      auto writer = HistoryWriter::open_writer(path, {.busy_timeout = std::chrono::seconds(5)});
      for (int i = 0; i < 150; ++i) {
        (void)test::fill_history(writer, {.cycles = 1,
                                          .first_start_unix_s = now + i,
                                          .seed = static_cast<std::uint64_t>(i) + 100,
                                          .trace_points = 100});
      }
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  RetentionWorker worker(path, {.trace_max_age_days = 1.0, .batch_size = 10},
                         std::chrono::milliseconds(20));
  const auto report = worker.wait_for_passes(1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the writer failed while retention ran";
  worker.check();
  EXPECT_EQ(report.traces_dropped, 800);
  auto store = HistoryReader::open_reader(path);
  EXPECT_EQ(store.cycle_count(), 950);
  EXPECT_EQ(store.integrity_check(), "ok");
}

TEST(StoreRetention, WorkerRefusesABadPolicyAtConfigurationTime) {
  test::TempDir dir;
  EXPECT_THROW(RetentionWorker(dir.file("h.db"), {.batch_size = 0}, std::chrono::seconds(1)),
               std::invalid_argument);
  EXPECT_THROW(RetentionWorker(dir.file("h.db"), {}, std::chrono::milliseconds(0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::daemon::store
