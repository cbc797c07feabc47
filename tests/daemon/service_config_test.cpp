// Configuration, durations, --device flags: the user-facing parsing of gravitasd.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "daemon/service/config.hpp"
#include "daemon/service/duration.hpp"

namespace gravitas::daemon::service {
namespace {

using std::chrono::milliseconds;

TEST(Duration, ParsesTheDocumentedForms) {
  EXPECT_EQ(parse_duration("0"), milliseconds(0));
  EXPECT_EQ(parse_duration("500ms"), milliseconds(500));
  EXPECT_EQ(parse_duration("30s"), milliseconds(30000));
  EXPECT_EQ(parse_duration("5m"), milliseconds(300000));
  EXPECT_EQ(parse_duration("1h"), milliseconds(3600000));
  EXPECT_EQ(parse_duration("1h30m"), milliseconds(5400000));
}

TEST(Duration, RejectsBadTextWithTheAcceptedForms) {
  for (const char* bad : {"", "5", "-1s", "1.5s", "10x", "s", "1 s", "99999999999h"}) {
    try {
      (void)parse_duration(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("500ms"), std::string::npos) << e.what();
    }
  }
}

// Found by tests/fuzz/duration_fuzz.cpp (corpus/duration/sum-over-limit): a sum past the largest
// single number was accepted, its formatted form was refused, and long sums overflowed.
TEST(Duration, RejectsASumPastTheLargestDuration) {
  EXPECT_EQ(parse_duration("2147483647h"), std::chrono::hours(2147483647));
  std::string sum_1200;
  for (int i = 0; i < 1200; ++i) {
    sum_1200 += "2147483647h";
  }
  for (const std::string& bad :
       {std::string("2147483647h7483647h"), std::string("2147483647h1ms"), sum_1200}) {
    try {
      (void)parse_duration(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("the total is too large"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Duration, FormatReadsBackOverManySeededValues) {
  const std::uint64_t seed = 20240501;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::int64_t> ms(0, 48LL * 3600 * 1000);
  for (int i = 0; i < 2000; ++i) {
    const milliseconds value(ms(random));
    ASSERT_EQ(parse_duration(format_duration(value)), value)
        << "seed " << seed << " value " << value.count() << " text " << format_duration(value);
  }
}

TEST(Config, EmbeddedDefaultParsesAndValidates) {
  const auto config = parse_config(embedded_config(), "embedded");
  validate(config);
  ASSERT_EQ(config.devices.size(), 1U);
  EXPECT_EQ(config.devices[0].model, "two-link");
  EXPECT_EQ(config.interval, milliseconds(10000));
  EXPECT_TRUE(config.network.localhost_only);
  EXPECT_FALSE(config.test_mode);
  EXPECT_EQ(config.domain_id, 0);
  EXPECT_EQ(config.retention, RetentionConfig{});
  EXPECT_EQ(config.retention.interval, milliseconds(3600000));
  EXPECT_DOUBLE_EQ(config.retention.trace_max_age_days, 90.0);
}

TEST(Config, ReadsEveryKeyOfAFleet) {
  const auto config = parse_config(R"(
[daemon]
runner = "synthetic"
test_mode = true
cycles = 4
[schedule]
interval = "5m"
[[device]]
id = "a"
model = "two-link"
seed = 7
[[device]]
id = "b"
model = "six-dof"
seed = 8
method = "paper"
[thresholds]
max_current_fraction_warn = 0.8
stale_after_intervals = 5
[storage]
path = "/tmp/x.db"
retention_interval = "30m"
trace_max_age_days = 7
verdict_max_age_days = 365.5
cycle_max_age_days = 3650
[dds]
domain = 12
localhost_only = false
interfaces = ["10.0.0.2"]
peers = ["10.0.0.3"]
liveliness_lease = "2s"
[commands]
token = "secret"
)",
                                   "fleet.toml");
  validate(config);
  EXPECT_TRUE(config.test_mode);
  EXPECT_EQ(config.cycles, 4U);
  EXPECT_EQ(config.interval, milliseconds(300000));
  ASSERT_EQ(config.devices.size(), 2U);
  EXPECT_EQ(config.devices[1].id, "b");
  EXPECT_EQ(config.devices[1].seed, 8U);
  EXPECT_EQ(config.devices[1].method, "paper");
  EXPECT_DOUBLE_EQ(config.thresholds.max_current_fraction_warn, 0.8);
  EXPECT_EQ(config.thresholds.stale_after_intervals, 5);
  EXPECT_EQ(config.storage_path, "/tmp/x.db");
  EXPECT_EQ(config.retention.interval, milliseconds(1800000));
  EXPECT_DOUBLE_EQ(config.retention.trace_max_age_days, 7.0);
  EXPECT_DOUBLE_EQ(config.retention.verdict_max_age_days, 365.5);
  EXPECT_DOUBLE_EQ(config.retention.cycle_max_age_days, 3650.0);
  EXPECT_EQ(config.domain_id, 12);
  EXPECT_FALSE(config.network.localhost_only);
  EXPECT_EQ(config.network.interfaces, std::vector<std::string>{"10.0.0.2"});
  EXPECT_EQ(config.network.peers, std::vector<std::string>{"10.0.0.3"});
  EXPECT_EQ(config.liveliness_lease, milliseconds(2000));
  EXPECT_EQ(config.command_token, "secret");
}

void expect_rejected(const std::string& text, const std::string& needle) {
  try {
    auto config = parse_config(text, "bad.toml");
    validate(config);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.toml"), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << "expected '" << needle << "' in: " << what;
  }
}

TEST(Config, BadFilesNameTheKeyAndTheProblem) {
  const std::string device = "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n";
  expect_rejected("[schedule]\ninterval = \"5\"\n" + device, "schedule.interval");
  expect_rejected("[schedule]\nintervall = \"5s\"\n" + device, "schedule.intervall");
  expect_rejected("[dds]\ndomain = 500\n" + device, "dds.domain");
  expect_rejected("[dds]\ndomain = \"x\"\n" + device, "dds.domain");
  expect_rejected("[daemon]\nrunner = \"magic\"\n" + device, "daemon.runner");
  expect_rejected("[[device]]\nmodel = \"two-link\"\n", "device[0].id");
  expect_rejected(device + device, "used twice");
  expect_rejected("[[device]]\nid = \"a\"\nmodel = \"two-link\"\nseed = -3\n", "seed");
  expect_rejected("[thresholds]\nmax_current_fraction_warn = -1\n" + device,
                  "max_current_fraction_warn");
  expect_rejected("[storage]\ntrace_max_age_days = -1\n" + device, "storage.trace_max_age_days");
  expect_rejected("[storage]\ncycle_max_age_days = \"1d\"\n" + device,
                  "storage.cycle_max_age_days");
  expect_rejected("[storage]\nretention_interval = \"1d\"\n" + device,
                  "storage.retention_interval");
  expect_rejected("this is = = not toml", "TOML syntax error");
  expect_rejected("[daemon]\ncycles = 1\n", "no device configured");
}

TEST(Config, FleetKeysHaveDefaultsAndChecks) {
  const auto embedded = parse_config(embedded_config(), "embedded");
  EXPECT_EQ(embedded.workers, 0U);
  EXPECT_DOUBLE_EQ(embedded.jitter, 0.1);
  EXPECT_EQ(embedded.cycle_timeout, milliseconds(600000));
  EXPECT_EQ(embedded.diagnostics_period, milliseconds(1000));
  EXPECT_TRUE(embedded.network.discovery_servers.empty());
  EXPECT_FALSE(embedded.domain_given);  // so ROS_DOMAIN_ID may choose it

  const std::string device = "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n";
  const auto config = parse_config(
      "[daemon]\nworkers = 3\n[schedule]\njitter = 0.25\ncycle_timeout = \"30s\"\n"
      "[dds]\ndomain = 7\ndiagnostics_period = \"0\"\n"
      "discovery_servers = [\"127.0.0.1:11811\"]\n" +
          device,
      "fleet.toml");
  EXPECT_EQ(config.workers, 3U);
  EXPECT_DOUBLE_EQ(config.jitter, 0.25);
  EXPECT_EQ(config.cycle_timeout, milliseconds(30000));
  EXPECT_EQ(config.diagnostics_period, milliseconds(0));
  EXPECT_EQ(config.network.discovery_servers, std::vector<std::string>{"127.0.0.1:11811"});
  EXPECT_TRUE(config.domain_given);

  expect_rejected("[daemon]\nworkers = -1\n" + device, "daemon.workers");
  expect_rejected("[schedule]\njitter = 0.6\n" + device, "schedule.jitter");
  expect_rejected("[schedule]\ncycle_timeout = \"10\"\n" + device, "schedule.cycle_timeout");
  expect_rejected("[dds]\ndiagnostics_period = 1\n" + device, "dds.diagnostics_period");
  expect_rejected("[dds]\ndiscovery_servers = \"127.0.0.1:11811\"\n" + device,
                  "dds.discovery_servers");
}

TEST(Config, DeviceFlagForms) {
  auto d = parse_device_flag("six-dof", 0);
  EXPECT_EQ(d.id, "hand-1");
  EXPECT_EQ(d.model, "six-dof");
  EXPECT_EQ(d.seed, 1U);
  d = parse_device_flag("left=two-link:42", 3);
  EXPECT_EQ(d.id, "left");
  EXPECT_EQ(d.model, "two-link");
  EXPECT_EQ(d.seed, 42U);
  EXPECT_THROW((void)parse_device_flag("a=two-link:x", 0), std::invalid_argument);
  EXPECT_THROW((void)parse_device_flag("a=", 0), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::daemon::service
