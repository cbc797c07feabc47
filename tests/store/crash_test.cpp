// A cycle is stored whole or not at all: a real writer process is killed with SIGKILL at seeded
// random moments, over many runs on one database, and after each kill the file must pass
// PRAGMA integrity_check and hold every cycle the writer reported as committed, complete.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <random>
#include <thread>

#include "daemon/store/history_writer.hpp"
#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"
#include "tests/store/whole_cycles.hpp"

namespace gravitas::daemon::store {
namespace {

struct Committed {
  std::int64_t cycle;
  std::uint64_t seed;
};

CycleRecord record_for(std::uint64_t seed) { return test::random_cycle_record(seed, 6, 400); }

[[noreturn]] void writer_child(const std::filesystem::path& path, std::uint64_t first_seed,
                               int pipe_fd) {
  try {
    auto store = HistoryWriter::open_writer(path, {.max_trace_points_per_series = 0});
    for (std::uint64_t seed = first_seed;; ++seed) {
      const Committed done{store.insert_cycle(record_for(seed)), seed};
      // Reported only after insert_cycle returned, i.e. after COMMIT.
      if (write(pipe_fd, &done, sizeof done) != static_cast<ssize_t>(sizeof done)) {
        _exit(4);
      }
    }
  } catch (...) {
    _exit(3);
  }
}

TEST(CrashSafety, SigkillAtRandomPointsNeverLosesOrTearsACycle) {
  test::TempDir dir;
  const auto path = dir.file("history.db");
  constexpr int kRuns = 60;
  const std::uint64_t base_seed = 4242;
  std::mt19937_64 rng(base_seed);
  // Up to 0.2 s: the first kills land while the file is created and migrated, later ones
  // anywhere in a stream of cycles that each take milliseconds to write.
  std::uniform_int_distribution<int> delay_us(0, 200000);
  std::map<std::int64_t, std::uint64_t> reported;
  std::int64_t stored_before = 0;
  int killed_mid_stream = 0;

  for (int run = 0; run < kRuns; ++run) {
    const std::uint64_t first_seed =
        base_seed + std::uint64_t{1000000} * static_cast<std::uint64_t>(run + 1);
    const int delay = delay_us(rng);
    SCOPED_TRACE("run " + std::to_string(run) + " seed " + std::to_string(base_seed) +
                 " kill after " + std::to_string(delay) + " us");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      writer_child(path, first_seed, fds[1]);
    }
    close(fds[1]);
    std::this_thread::sleep_for(std::chrono::microseconds(delay));
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the writer exited by itself with " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    Committed done{};
    int reported_now = 0;
    while (read(fds[0], &done, sizeof done) == static_cast<ssize_t>(sizeof done)) {
      reported[done.cycle] = done.seed;
      ++reported_now;
    }
    close(fds[0]);
    killed_mid_stream += reported_now > 0 ? 1 : 0;

    if (!std::filesystem::exists(path)) {
      continue;  // killed before the file was created
    }
    // What the restarted daemon would see: open, recover the WAL, check.
    Connection check(path, SQLITE_OPEN_READWRITE);
    sqlite3_busy_timeout(check.handle(), 5000);
    const auto version = check.query_int("PRAGMA user_version", "t");
    if (version == 0) {
      EXPECT_EQ(check.query_int("SELECT count(*) FROM sqlite_schema", "t"), 0)
          << "a migration was left half-done";
      continue;
    }
    EXPECT_EQ(check.query_text("PRAGMA integrity_check", "t"), "ok");
    EXPECT_EQ(check.query_int("SELECT count(*) FROM pragma_foreign_key_check", "t"), 0);
    EXPECT_EQ(test::torn_cycle_count(check, /*with_verdicts=*/false), 0) << "a cycle is torn";
    const auto stored = check.query_int("SELECT count(*) FROM cycles", "t");
    // At most one cycle committed after the last report (killed between COMMIT and write()).
    EXPECT_LE(stored - stored_before - reported_now, 1);
    EXPECT_GE(stored - stored_before, reported_now);
    stored_before = stored;
  }
  auto store = HistoryReader::open_reader(path);
  for (const auto& [cycle, seed] : reported) {
    const auto back = store.cycle(cycle);
    ASSERT_TRUE(back.has_value()) << "committed cycle " << cycle << " (seed " << seed
                                  << ") is missing";
    const auto expected = record_for(seed);
    EXPECT_EQ(back->result.seed, seed);
    ASSERT_EQ(back->result.joints.size(), 6U);
    EXPECT_EQ(back->result.joints[3].reason, expected.result.joints[3].reason);
    EXPECT_EQ(back->result.trace.size(), expected.result.trace.size());
    EXPECT_EQ(back->result.trace.back().parameters, expected.result.trace.back().parameters);
  }
  // The test means something only if most kills hit a writer in full flow.
  EXPECT_GT(killed_mid_stream, kRuns / 2);
  EXPECT_GT(reported.size(), 100U);
  std::cout << "crash test: " << kRuns << " kills, " << killed_mid_stream << " mid-stream, "
            << reported.size() << " committed cycles verified, " << store.cycle_count()
            << " stored\n";
}

}  // namespace
}  // namespace gravitas::daemon::store
