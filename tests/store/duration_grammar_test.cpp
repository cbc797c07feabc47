// One grammar of durations: every unit spelling the CLI's relative times read, the daemon's
// durations read too, and every duration the daemon writes, the CLI reads.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <ctime>
#include <random>
#include <stdexcept>
#include <string>

#include "daemon/cli/time_parse.hpp"
#include "daemon/time/duration.hpp"

namespace gravitas::daemon {
namespace {

constexpr double kNow = 1797133496.0;  // 2026-12-13T03:44:56Z

std::string upper(std::string text) {
  for (auto& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

TEST(DurationGrammar, TheDaemonReadsEveryUnitTheCliReads) {
  const auto max_us = std::chrono::microseconds(time::kMaxDuration).count();
  ASSERT_EQ(time::units().size(), 31U);
  for (const auto& unit : time::units()) {
    const std::string name(unit.name);
    SCOPED_TRACE(name);
    // The smallest count that is a whole number of milliseconds ("1000us", "1s").
    const std::int64_t count = unit.microseconds < 1000 ? 1000 / unit.microseconds : 1;
    const std::string text = std::to_string(count) + name;
    const double seconds = static_cast<double>(count * unit.microseconds) / 1e6;
    EXPECT_EQ(cli::parse_time("-" + text, kNow), kNow - seconds);
    EXPECT_EQ(cli::parse_time(text + " ago", kNow), kNow - seconds);
    const std::int64_t ms = count * unit.microseconds / 1000;
    if (count * unit.microseconds <= max_us) {
      EXPECT_EQ(time::parse_duration(text), std::chrono::milliseconds(ms));
      EXPECT_EQ(time::parse_duration(" " + std::to_string(count) + " " + name + " "),
                std::chrono::milliseconds(ms));
    } else {
      // Months and years are read, and refused for their length, not their spelling.
      try {
        (void)time::parse_duration(text);
        ADD_FAILURE() << "accepted " << text << ", longer than the maximum";
      } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("longer than the maximum of 168h"),
                  std::string::npos)
            << error.what();
      }
    }
    if (name.size() > 1) {
      EXPECT_EQ(cli::parse_time("-" + std::to_string(count) + upper(name), kNow), kNow - seconds);
      if (count * unit.microseconds <= max_us) {
        EXPECT_EQ(time::parse_duration(std::to_string(count) + upper(name)),
                  std::chrono::milliseconds(ms));
      }
    }
  }
}

TEST(DurationGrammar, TheCliReadsEveryDurationTheDaemonWrites) {
  setenv("TZ", "UTC0", 1);
  tzset();
  const std::uint64_t seed = 20261220;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::int64_t> ms(1, time::kMaxDuration.count());
  for (int i = 0; i < 2000; ++i) {
    const std::chrono::milliseconds value(ms(random));
    const std::string text = time::format_duration(value);
    ASSERT_EQ(cli::parse_time("+" + text, kNow), kNow + static_cast<double>(value.count()) / 1e3)
        << "seed " << seed << " text " << text;
  }
}

TEST(DurationGrammar, BothRefuseABareNumberTheSameWay) {
  std::string daemon_reason;
  std::string cli_reason;
  try {
    (void)time::parse_duration("10");
  } catch (const std::invalid_argument& error) {
    daemon_reason = error.what();
  }
  try {
    (void)cli::parse_time("-10", kNow);
  } catch (const std::invalid_argument& error) {
    cli_reason = error.what();
  }
  const std::string reason = "a unit is missing after 10: add one, e.g. 10s";
  EXPECT_NE(daemon_reason.find(reason), std::string::npos) << daemon_reason;
  EXPECT_NE(cli_reason.find(reason), std::string::npos) << cli_reason;
}

}  // namespace
}  // namespace gravitas::daemon
