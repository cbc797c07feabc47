// A full disk under the real gravitasd: the daemon's history lives on a small tmpfs of its own
// (an unprivileged user and mount namespace, `unshare -Urm`), which the test fills and frees
// through /proc/<pid>/root. The file system answers ENOSPC for real; nothing is mocked. SQLite
// resolves /proc/<pid>/root to "/", so the test reads the history from a copy the namespace's
// shell makes after gravitasd has exited.
#include <signal.h>

#include <fstream>
#include <regex>

#include "daemon/store/history_writer.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"
#include "tests/store/whole_cycles.hpp"

namespace gravitas::test {
namespace {

namespace store = gravitas::daemon::store;

constexpr int kDomain = 232;

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

class GravitasdFullDisk : public GravitasdTest {
 protected:
  void SetUp() override {
    GravitasdTest::SetUp();
    if (run_capture({"/usr/bin/unshare", "-Urm", "/bin/true"}, milliseconds(10000)).first != 0) {
      GTEST_SKIP() << "unprivileged user namespaces are not available (unshare -Urm failed); "
                      "this test needs them for a tmpfs of its own";
    }
    fs::create_directories(dir_ / "disk");
    config_ = write_config(
        "full.toml",
        "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"200ms\"\n"
        "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n[synthetic]\ncycle_time = \"10ms\"\n");
  }

  std::string db_inside() const { return (dir_ / "disk" / "history.db").string(); }

  // gravitasd with its history on a 16 MiB tmpfs, under a shell (the child's pid) that forwards
  // SIGTERM, exits with gravitasd's status (128 + n when a signal ended it) and copies the
  // history out to out/ afterwards. `before` runs after the mount, before gravitasd starts.
  std::unique_ptr<ChildProcess> start_on_tmpfs(const std::string& before = "") {
    fs::create_directories(dir_ / "out");
    const std::string script =
        "mount -t tmpfs -o size=16m tmpfs \"$0\" || exit 90\n" + before +
        "\n\"$@\" & pid=$!\ntrap 'kill -TERM $pid' TERM\nwait $pid; rc=$?\n"
        "while kill -0 $pid 2>/dev/null; do wait $pid; rc=$?; done\n"
        "for f in history.db history.db-wal; do [ -f \"$0/$f\" ] && cp \"$0/$f\" \"" +
        (dir_ / "out").string() + "/\"; done\nexit $rc";
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{"/usr/bin/unshare", "-Urm", "/bin/sh", "-c", script,
                                 (dir_ / "disk").string(), gravitasd_path(), "--config", config_,
                                 "--domain", std::to_string(kDomain), "--db", db_inside()},
        std::map<std::string, std::string>{}, path("gravitasd.log"));
  }

  // The daemon's tmpfs as the test sees it.
  static fs::path disk_of(const ChildProcess& daemon, const fs::path& inside) {
    return fs::path("/proc/" + std::to_string(daemon.pid()) + "/root") / inside.relative_path();
  }

  // Writes a filler file until the file system is full.
  static void fill(const fs::path& disk) {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string chunk(64 * 1024, '\0');
    for (int i = 0;
         i < 1024 && filler.write(chunk.data(), static_cast<std::streamsize>(chunk.size())); ++i) {
      filler.flush();
    }
  }

  static bool running(ChildProcess& daemon) {
    return !daemon.wait(milliseconds(0)).has_value() && daemon.killed_by() == 0;
  }

  // The stored cycles of hand-1 in the newest run, in the copy made after gravitasd exited:
  // whole, their daemon cycle numbers 1..n with no gap. Returns n.
  std::int64_t check_history() const {
    auto history = store::HistoryReader::open_reader(dir_ / "out" / "history.db");
    EXPECT_EQ(history.integrity_check(), "ok");
    EXPECT_EQ(torn_cycle_count(history.connection(), /*with_verdicts=*/true), 0);
    const auto& c = history.connection();
    const auto run = c.query_int("SELECT max(id) FROM daemon_runs", "run");
    const auto n =
        c.query_int("SELECT count(*) FROM cycles WHERE run_ref = " + std::to_string(run), "count");
    const auto top = c.query_int(
        "SELECT coalesce(max(json_extract(settings_json, '$.daemon_cycle')), 0) FROM cycles "
        "WHERE run_ref = " +
            std::to_string(run),
        "max");
    EXPECT_EQ(top, n) << "a completed cycle of run " << run << " is missing";
    return n;
  }

  // The newest health sample of hand-1 joint 1 whose store_state is `state`.
  static bool health_says(gdds::SampleReader<gravitas::msg::JointHealth>& reader,
                          const std::string& state) {
    const auto got = collect(
        reader, [&](const auto& all) { return !all.empty() && all.back().store_state() == state; });
    if (got.empty() || got.back().store_state() != state) {
      return false;
    }
    if (state != "ok") {
      EXPECT_GE(got.back().level(), 2) << got.back().message();
      EXPECT_NE(got.back().message().find("history not stored"), std::string::npos)
          << got.back().message();
    }
    return true;
  }

  std::string config_;
};

TEST_F(GravitasdFullDisk, KeepsRunningLogsOnceReportsInHealthAndStoresAgainWhenSpaceReturns) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-full-disk");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  auto daemon = start_on_tmpfs();
  ASSERT_TRUE(wait_for_log(*daemon, "cycles completed)")) << daemon->stderr_text();
  const auto disk = disk_of(*daemon, dir_ / "disk");
  ASSERT_TRUE(health_says(health, "ok"));

  fill(disk);
  ASSERT_TRUE(wait_for_log(*daemon, "error: history: cannot store cycles (store_state full)"))
      << daemon->stderr_text();
  ASSERT_TRUE(wait_for_log(*daemon, "not stored yet: store full")) << daemon->stderr_text();
  EXPECT_TRUE(health_says(health, "full"));
  std::this_thread::sleep_for(milliseconds(2000));  // several cycles and retries on a full disk
  ASSERT_TRUE(running(*daemon)) << daemon->stderr_text();
  EXPECT_EQ(count_of(daemon->stderr_text(), "history: cannot store cycles"), 1U)
      << "a full disk is logged once per episode\n"
      << daemon->stderr_text();

  fs::remove(disk / "filler");
  ASSERT_TRUE(wait_for_log(*daemon, "notice: history: storing again", milliseconds(30000)))
      << daemon->stderr_text();
  EXPECT_TRUE(health_says(health, "ok"));
  ASSERT_TRUE(wait_for_log(*daemon, "cycles completed)")) << daemon->stderr_text();
  const std::regex last_cycle(
      R"(hand-1 cycle (\d+): \w+, worst joint \w+ \(\d+ cycles completed\))");
  const std::string log = daemon->stderr_text();
  std::int64_t logged = 0;
  for (std::sregex_iterator it(log.begin(), log.end(), last_cycle), end; it != end; ++it) {
    logged = std::stoll((*it)[1]);
  }

  // A second episode is logged again; a stop on a full disk ends cleanly (it aborted).
  fill(disk);
  const std::string episode = "error: history: cannot store cycles";
  const auto second_episode_queues = [&] {
    const std::string text = daemon->stderr_text();
    const auto first = text.find(episode);
    const auto second = text.find(episode, first + 1);
    return second != std::string::npos &&
           text.find("not stored yet: store full", second) != std::string::npos;
  };
  for (const auto deadline = Clock::now() + milliseconds(10000);
       !second_episode_queues() && Clock::now() < deadline;) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(second_episode_queues()) << daemon->stderr_text();
  EXPECT_EQ(count_of(daemon->stderr_text(), episode), 2U);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0) << daemon->stderr_text();
  EXPECT_EQ(daemon->killed_by(), 0);
  EXPECT_NE(daemon->stderr_text().find("error: history: stopping with"), std::string::npos)
      << daemon->stderr_text();
  // Every cycle completed up to the recovery is stored, whole, none missing from the episode.
  EXPECT_GE(check_history(), logged);
}

TEST_F(GravitasdFullDisk, ARestartOnAFullDiskRunsReportsTheStoreAndOpensItOnceSpaceReturns) {
  gdds::Participant p(kDomain, gdds::NetworkSettings{}, "test-full-restart");
  gdds::SampleReader<gravitas::msg::JointHealth> health(p, gdds::Channel::kHealth);
  // A first run stores two cycles and exits; then the disk is filled and gravitasd restarts.
  const std::string first = std::string("\"$1\" --config \"$3\" --domain ") +
                            std::to_string(kDomain) + " --db \"$7\" --cycles 2 > \"" +
                            path("first.log") + "\" 2>&1 || exit 91\n" +
                            "head -c 64M /dev/zero > \"$0/filler\" 2>/dev/null";
  auto daemon = start_on_tmpfs(first);
  ASSERT_TRUE(wait_for_log(*daemon, "error: history: cannot store cycles", milliseconds(20000)))
      << daemon->stderr_text();
  EXPECT_TRUE(wait_for_log(*daemon, "gravitasd ready")) << daemon->stderr_text();
  EXPECT_TRUE(wait_for_log(*daemon, "not stored yet")) << daemon->stderr_text();
  std::this_thread::sleep_for(milliseconds(1500));
  ASSERT_TRUE(running(*daemon)) << daemon->stderr_text();
  const auto disk = disk_of(*daemon, dir_ / "disk");
  const auto failing = collect(health, [](const auto& all) {
    return !all.empty() && !all.back().store_state().empty() && all.back().store_state() != "ok";
  });
  ASSERT_FALSE(failing.empty());
  EXPECT_NE(failing.back().store_state(), "ok");

  fs::remove(disk / "filler");
  ASSERT_TRUE(wait_for_log(*daemon, "notice: history: storing again", milliseconds(30000)))
      << daemon->stderr_text();
  EXPECT_TRUE(wait_for_log(*daemon, "(run 2, 2 cycles stored before)")) << daemon->stderr_text();
  EXPECT_TRUE(health_says(health, "ok"));
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0) << daemon->stderr_text();
  EXPECT_GE(check_history(), 1);
}

// What waiting cannot fix ends the start with the reason and exit status 1, never a crash.
TEST_F(GravitasdTest, AHistoryFileThatCannotBeUsedEndsTheStartWithItsReasonAndExitOne) {
  std::ofstream(path("history.db"), std::ios::binary) << std::string(8192, '\x5a');
  auto daemon = start({"--runner", "synthetic", "--domain", std::to_string(kDomain)});
  EXPECT_EQ(daemon->wait(milliseconds(15000)), 1) << daemon->stderr_text();
  EXPECT_EQ(daemon->killed_by(), 0);
  EXPECT_NE(daemon->stderr_text().find("error: gravitasd: history database"), std::string::npos)
      << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("not a SQLite database"), std::string::npos)
      << daemon->stderr_text();
}

}  // namespace
}  // namespace gravitas::test
