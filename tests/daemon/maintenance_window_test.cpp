// schedule.window: parsing and the arithmetic of "inside" and "until it opens", over every
// minute of the day for windows that do and do not pass midnight.
#include "daemon/service/maintenance_window.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "daemon/service/config.hpp"

namespace gravitas::daemon::service {
namespace {

TEST(MaintenanceWindow, ParsesAndPrintsItsSpelling) {
  EXPECT_EQ(parse_window("02:00-04:30"), (MaintenanceWindow{120, 270}));
  EXPECT_EQ(parse_window("22:00-02:00").to_string(), "22:00-02:00");
  for (const std::string bad : {"", "2:00-4:00", "02:00", "02:00-24:00", "02:60-03:00",
                                "02:00-02:00", "02:00 - 04:00", "0a:00-04:00"}) {
    EXPECT_THROW((void)parse_window(bad), std::invalid_argument) << bad;
  }
}

TEST(MaintenanceWindow, EveryMinuteIsInsideOrWaitsExactlyUntilTheOpening) {
  for (const auto& window :
       {parse_window("02:00-04:00"), parse_window("22:30-01:15"), parse_window("00:00-23:59")}) {
    for (int minute = 0; minute < 24 * 60; ++minute) {
      const int wait = window.minutes_until_open(minute);
      const bool inside = window.contains(minute);
      EXPECT_EQ(wait == 0, inside) << window.to_string() << " at " << minute;
      if (!inside) {
        EXPECT_TRUE(window.contains((minute + wait) % (24 * 60)));
        EXPECT_FALSE(window.contains((minute + wait - 1) % (24 * 60)))
            << window.to_string() << " at " << minute << ": it opened earlier";
      }
    }
  }
  const auto night = parse_window("22:30-01:15");
  EXPECT_TRUE(night.contains(23 * 60));
  EXPECT_TRUE(night.contains(60));
  EXPECT_FALSE(night.contains(75));
  EXPECT_EQ(night.minutes_until_open(75), 21 * 60 + 15);
}

TEST(MaintenanceWindow, TheConfigKeyIsParsedOnceAndABadOneNamesIt) {
  const auto config = parse_config("[schedule]\nwindow = \"02:00-04:00\"\n", "test.toml");
  ASSERT_TRUE(config.window);
  EXPECT_EQ(config.window->to_string(), "02:00-04:00");
  EXPECT_FALSE(parse_config("", "test.toml").window);
  try {
    (void)parse_config("[schedule]\nwindow = \"2am-4am\"\n", "test.toml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("schedule.window"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("HH:MM-HH:MM"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gravitas::daemon::service
