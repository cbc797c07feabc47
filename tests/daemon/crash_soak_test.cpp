// Crash safety of the real daemon: gravitasd (synthetic runner, a cycle every few tens of ms on
// two devices) is SIGKILLed at seeded random moments, again and again on one database. After
// each kill the file must pass PRAGMA integrity_check, every stored cycle must be whole (joint
// rows, trace points, verdicts) and every cycle the daemon logged as completed, a line it
// writes only after the cycle's COMMIT, must be in the file.
//
// GRAVITAS_SOAK_KILLS (default 50) and GRAVITAS_SOAK_SEED (default 1414) set the run;
// tests/bench/crash_soak.sh runs the 1,000 kills of docs/STORE.md.
#include <signal.h>
#include <sqlite3.h>

#include <cstdlib>
#include <iostream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "daemon/store/connection.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"
#include "tests/store/whole_cycles.hpp"

namespace gravitas::test {
namespace {

namespace store = gravitas::daemon::store;

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::stoull(text) : fallback;
}

// (run id, device id, daemon cycle)
using CycleKey = std::tuple<std::int64_t, std::string, std::int64_t>;

// The run id the daemon announced and the cycles it logged as stored; a cycle line carries the
// run's own cycle number per device.
std::pair<std::optional<std::int64_t>, std::vector<CycleKey>> committed_cycles(
    const std::string& log) {
  // Info records are plain; a cycle whose worst joint is ERROR is a warning.
  static const std::regex run_line(R"(^history: .* \(run (\d+), )");
  static const std::regex cycle_line(
      R"(^(?:warning: )?(\S+) cycle (\d+): \w+, worst joint \w+ \(\d+ cycles completed\)$)");
  std::optional<std::int64_t> run;
  std::vector<CycleKey> cycles;
  std::istringstream lines(log);
  std::string line;
  std::smatch m;
  while (std::getline(lines, line)) {
    if (!run && std::regex_search(line, m, run_line)) {
      run = std::stoll(m[1]);
    } else if (std::regex_match(line, m, cycle_line) && run) {
      cycles.emplace_back(*run, m[1], std::stoll(m[2]));
    }
  }
  return {run, cycles};
}

class GravitasdCrashSoak : public GravitasdTest {};

TEST_F(GravitasdCrashSoak, SigkillAtRandomPointsKeepsEveryCommittedCycleWhole) {
  const auto kills = static_cast<int>(env_number("GRAVITAS_SOAK_KILLS", 50));
  const std::uint64_t seed = env_number("GRAVITAS_SOAK_SEED", 1414);
  SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(kills) + " kills");
  const auto config =
      write_config("soak.toml",
                   "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"40ms\"\n"
                   "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n"
                   "[[device]]\nid = \"hand-2\"\nmodel = \"two-link\"\nseed = 7\n"
                   "[synthetic]\ncycle_time = \"5ms\"\n");
  std::mt19937_64 rng(seed);
  // Up to 1.5 s: early kills land in the start (open, migration, DDS), later ones in a stream
  // of cycles.
  std::uniform_int_distribution<int> delay_ms(0, 1500);
  std::set<CycleKey> reported;
  int mid_stream = 0;
  const auto started = Clock::now();
  const std::string db = path("history.db");

  for (int kill = 0; kill < kills; ++kill) {
    const int delay = delay_ms(rng);
    SCOPED_TRACE("kill " + std::to_string(kill) + " after " + std::to_string(delay) + " ms");
    {
      auto daemon = start({"--config", config, "--domain", "231"}, {}, "soak.log");
      std::this_thread::sleep_for(milliseconds(delay));
      daemon->signal(SIGKILL);
      ASSERT_FALSE(daemon->wait(milliseconds(10000)).has_value())
          << "gravitasd exited by itself: " << daemon->stderr_text();
      ASSERT_EQ(daemon->killed_by(), SIGKILL);
      const auto [run, cycles] = committed_cycles(daemon->stderr_text());
      mid_stream += cycles.empty() ? 0 : 1;
      reported.insert(cycles.begin(), cycles.end());
    }
    if (!fs::exists(db)) {
      continue;  // killed before the file was created
    }
    // What the restarted daemon sees: open, recover the WAL, check.
    store::Connection check(db, SQLITE_OPEN_READWRITE);
    sqlite3_busy_timeout(check.handle(), 5000);
    if (check.query_int("PRAGMA user_version", "version") == 0) {
      ASSERT_EQ(check.query_int("SELECT count(*) FROM sqlite_schema", "schema"), 0)
          << "a migration was left half-done";
      continue;
    }
    ASSERT_EQ(check.query_text("PRAGMA integrity_check", "integrity"), "ok");
    ASSERT_EQ(check.query_int("SELECT count(*) FROM pragma_foreign_key_check", "keys"), 0);
    ASSERT_EQ(torn_cycle_count(check, /*with_verdicts=*/true), 0) << "a stored cycle is torn";
    // One scan per kill: the file's cycles as (run, device, daemon cycle).
    std::set<CycleKey> stored;
    auto rows = check.prepare(
        "SELECT c.run_ref, d.device_id, json_extract(c.settings_json, '$.daemon_cycle') FROM "
        "cycles c JOIN devices d ON d.id = c.device_ref");
    while (rows.step()) {
      stored.emplace(rows.column_int64(0), rows.column_text(1), rows.column_int64(2));
    }
    for (const auto& [run, device, cycle] : reported) {
      ASSERT_TRUE(stored.count({run, device, cycle}) == 1)
          << device << " cycle " << cycle << " of run " << run
          << " was logged as completed but is not in the file";
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  std::int64_t stored = 0;
  if (fs::exists(db)) {
    store::Connection check(db, SQLITE_OPEN_READONLY);
    stored = check.query_int("SELECT count(*) FROM cycles", "count");
  }
  // The soak means something only if most kills hit a daemon storing cycles.
  EXPECT_GT(mid_stream, kills / 2);
  std::cout << "crash soak: seed " << seed << ", " << kills << " kills (" << mid_stream
            << " mid-stream), " << reported.size()
            << " completed cycles checked after every later kill, " << stored << " cycles stored, "
            << wall_s << " s\n";
}

}  // namespace
}  // namespace gravitas::test
