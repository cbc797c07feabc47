// gravitasd --pace realtime: one full two-link calibration paced against the wall clock (about
// 40 s). It asserts what pacing guarantees on a loaded machine with or without SCHED_FIFO (never
// faster than the device's time, on the grid, consistent figures, stored and shown), not how
// well it paced: the miss limit is switched off so that a loaded CI keeps the cycle.

#include <sstream>

#include "daemon/store/history_reader.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

TEST_F(GravitasdTest, PacedCalibrationRunsOnTheWallClockAndStoresItsFigures) {
  constexpr int kDomain = 163;
  const std::string config =
      write_config("paced.toml",
                   "[daemon]\npace_max_miss_fraction = 1.0\n[[device]]\nid = \"hand-1\"\nmodel = "
                   "\"two-link\"\n");
  auto daemon = start({"--config", config, "--domain", std::to_string(kDomain), "--pace",
                       "realtime", "--interval", "0", "--cycles", "1"});
  const auto code = daemon->wait(milliseconds(110000));
  ASSERT_EQ(code, 0) << daemon->stderr_text();
  const std::string log = daemon->stderr_text();
  const auto paced_line = log.find("hand-1 cycle 1 paced: misses ");
  ASSERT_NE(paced_line, std::string::npos) << log;
  // Either SCHED_FIFO was granted or one warning says what is missing.
  const std::string warning = "warning: gravitasd: paced mode without full real-time rights: ";
  if (log.find("SCHED_FIFO 80", paced_line) == std::string::npos) {
    const auto first = log.find(warning);
    ASSERT_NE(first, std::string::npos) << log;
    EXPECT_NE(log.find("realtime.conf.example", first), std::string::npos) << log;
    EXPECT_EQ(log.find(warning, first + 1), std::string::npos) << "warned twice:\n" << log;
  }
  EXPECT_NE(log.find("hand-1 cycle 1: "), std::string::npos) << log;

  auto history = daemon::store::HistoryReader::open_reader(path("history.db"));
  const auto cycle = history.cycle(1, false);
  ASSERT_TRUE(cycle.has_value());
  ASSERT_TRUE(cycle->pace.is_object()) << cycle->settings.dump();
  const auto& pace = cycle->pace;
  const auto periods = pace.at("periods").get<std::int64_t>();
  const auto writes = pace.at("writes").get<std::int64_t>();
  const double period = pace.at("period_s").get<double>();
  EXPECT_DOUBLE_EQ(period, 1e-3);
  // One write per sample of device time (the calibration's, then its reference sweep's); each
  // deadline met by a write or skipped as a miss.
  EXPECT_GE(static_cast<double>(writes + 1) * period, cycle->result.sim_time_s) << pace.dump();
  EXPECT_GE(periods, writes - 1);
  EXPECT_GE(pace.at("misses").get<std::int64_t>() + pace.at("braked_misses").get<std::int64_t>(),
            periods - (writes - 1));
  // On the grid: the last write is at or after deadline number `periods`, less than a period
  // later (no drift), and the cycle took at least the device's time in wall time.
  const double elapsed = pace.at("elapsed_s").get<double>();
  EXPECT_GE(elapsed, static_cast<double>(periods) * period - 1e-9) << pace.dump();
  EXPECT_LT(elapsed, static_cast<double>(periods + 1) * period + 1e-9) << pace.dump();
  EXPECT_GE(cycle->result.wall_time_s, elapsed) << pace.dump();
  EXPECT_LE(pace.at("jitter_p50_s").get<double>(), pace.at("jitter_p99_s").get<double>());
  EXPECT_LE(pace.at("jitter_p99_s").get<double>(), pace.at("jitter_max_s").get<double>());
  EXPECT_GT(pace.at("worst_read_to_write_s").get<double>(), 0.0);

  const auto [cli_code, output] = run_capture(
      {gravitas_cli_path(), "show", "1", "--db", path("history.db")}, milliseconds(20000));
  ASSERT_EQ(cli_code, 0) << output;
  EXPECT_NE(output.find("paced: "), std::string::npos) << output;
  EXPECT_NE(output.find(" deadlines missed ("), std::string::npos) << output;
}

}  // namespace
}  // namespace gravitas::test
