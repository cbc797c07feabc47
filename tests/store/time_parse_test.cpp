// Command-line times: ISO 8601, keywords and journalctl-style relative forms.
#include "daemon/cli/time_parse.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <random>
#include <stdexcept>

#include "daemon/cli/output_format.hpp"

namespace gravitas::daemon::cli {
namespace {

constexpr double kNow = 1797133496.0;  // 2026-12-13T03:44:56Z
constexpr double kDay = 86400.0;

class TimeParse : public ::testing::Test {
 protected:
  void SetUp() override { set_zone("UTC0"); }
  void TearDown() override { set_zone("UTC0"); }
  static void set_zone(const char* zone) {
    setenv("TZ", zone, 1);
    tzset();
  }
};

TEST_F(TimeParse, Keywords) {
  EXPECT_EQ(parse_time("now", kNow), kNow);
  EXPECT_EQ(parse_time("today", kNow), 1797120000.0);
  EXPECT_EQ(parse_time("yesterday", kNow), 1797120000.0 - kDay);
  EXPECT_EQ(parse_time("tomorrow", kNow), 1797120000.0 + kDay);
  EXPECT_EQ(parse_time("  now ", kNow), kNow);
}

TEST_F(TimeParse, RelativeForms) {
  EXPECT_EQ(parse_time("-1h", kNow), kNow - 3600);
  EXPECT_EQ(parse_time("+30min", kNow), kNow + 1800);
  EXPECT_EQ(parse_time("-5m", kNow), kNow - 300);
  EXPECT_EQ(parse_time("-90s", kNow), kNow - 90);
  EXPECT_EQ(parse_time("2 days ago", kNow), kNow - 2 * kDay);
  EXPECT_EQ(parse_time("1h 30min ago", kNow), kNow - 5400);
  EXPECT_EQ(parse_time("1.5h ago", kNow), kNow - 5400);
  EXPECT_EQ(parse_time("3 weeks left", kNow), kNow + 21 * kDay);
  EXPECT_EQ(parse_time("1 year ago", kNow), kNow - 365.25 * kDay);
  EXPECT_EQ(parse_time("-1M", kNow), kNow - 30.44 * kDay);
  EXPECT_EQ(parse_time("-2 Days", kNow), kNow - 2 * kDay);
  EXPECT_EQ(parse_time("-250ms", kNow), kNow - 0.25);
}

TEST_F(TimeParse, Iso8601) {
  EXPECT_EQ(parse_time("2024-05-01", kNow), 1714521600.0);
  EXPECT_EQ(parse_time("2024-05-01T12:00:00Z", kNow), 1714521600.0 + 43200);
  EXPECT_EQ(parse_time("2024-05-01 12:00:00+02:00", kNow), 1714521600.0 + 36000);
  EXPECT_EQ(parse_time("2024-05-01T12:00:00+0200", kNow), 1714521600.0 + 36000);
  EXPECT_EQ(parse_time("2024-05-01T12:00:00-05", kNow), 1714521600.0 + 43200 + 18000);
  EXPECT_EQ(parse_time("2024-05-01T12:00", kNow), 1714521600.0 + 43200);
  EXPECT_EQ(parse_time("2024-05-01T12:00:00.250Z", kNow), 1714521600.0 + 43200.25);
  EXPECT_EQ(parse_time("2024-05-01 UTC", kNow), 1714521600.0);
  EXPECT_EQ(parse_time("@1714564800", kNow), 1714564800.0);
  EXPECT_EQ(parse_time("03:00", kNow), 1797120000.0 + 3 * 3600);
  EXPECT_EQ(parse_time("2024-02-29", kNow), 1709164800.0);
}

TEST_F(TimeParse, NoZoneMeansLocalTime) {
  set_zone("CET-1");
  EXPECT_EQ(parse_time("2024-01-15T12:00", kNow), parse_time("2024-01-15T11:00:00Z", kNow));
  EXPECT_EQ(parse_time("2024-01-15T12:00Z", kNow), parse_time("2024-01-15T12:00:00+00:00", kNow));
}

TEST_F(TimeParse, BadInputIsRefusedWithTheAcceptedForms) {
  for (const char* bad : {"", "2 days", "2024-02-30", "2024-13-01", "banana", "-1 fortnight",
                          "12:61", "2024-05-01T25:00", "@x", "2024-05-01T12:00+2:00", "ago"}) {
    SCOPED_TRACE(bad);
    try {
      (void)parse_time(bad, kNow);
      FAIL() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("ISO 8601"), std::string::npos) << error.what();
    }
  }
  try {
    (void)parse_time("2 days", kNow);
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("2 days ago"), std::string::npos) << error.what();
  }
}

// A bare number is refused as in the daemon's durations: "-90" could be seconds or minutes.
TEST_F(TimeParse, ABareNumberIsRefusedSayingToAddAUnit) {
  for (const char* bare : {"-90", "+5", "90 ago", "1h 30 ago"}) {
    SCOPED_TRACE(bare);
    try {
      (void)parse_time(bare, kNow);
      FAIL() << "accepted '" << bare << "'";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("a unit is missing after "), std::string::npos)
          << error.what();
      EXPECT_NE(std::string(error.what()).find("add one, e.g. "), std::string::npos)
          << error.what();
    }
  }
}

// @nan and @inf gave empty results and huge spans went through as if they were bounds.
TEST_F(TimeParse, NonFiniteAndOutOfRangeTimesAreRefused) {
  for (const char* bad :
       {"@nan", "@inf", "@-inf", "@NaN", "@1e400", "@1e300", "@-1e12", "@253402300800",
        "99999999999999999999 years ago", "-300000000000s", "+99999999999999999999y"}) {
    SCOPED_TRACE(bad);
    try {
      const double t = parse_time(bad, kNow);
      FAIL() << "accepted '" << bad << "' as " << t;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("ISO 8601"), std::string::npos) << error.what();
    }
  }
  try {
    (void)parse_time("@1e300", kNow);
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("outside the years 1 to 9999"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(parse_time("@253402300799", kNow), 253402300799.0);
  EXPECT_EQ(parse_time("@-62135596800", kNow), -62135596800.0);
  EXPECT_EQ(parse_time("9999-12-31T23:59:59Z", kNow), 253402300799.0);
}

TEST_F(TimeParse, PrintedTimesReadBack) {
  const std::uint64_t seed = 20261213;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> when(0.0, 4.0e9);
  for (int i = 0; i < 2000; ++i) {
    const double t = when(rng);
    ASSERT_EQ(parse_time(iso_utc(t), kNow), std::floor(t)) << "seed " << seed << " t " << t;
  }
}

}  // namespace
}  // namespace gravitas::daemon::cli
