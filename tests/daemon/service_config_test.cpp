// Configuration, durations, --device flags: the user-facing parsing of gravitasd.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "daemon/dds/qos.hpp"
#include "daemon/service/config.hpp"
#include "daemon/time/duration.hpp"

namespace gravitas::daemon::service {
namespace {

using std::chrono::milliseconds;
using time::format_duration;
using time::kMaxDuration;
using time::parse_duration;

TEST(Duration, ParsesTheDocumentedForms) {
  EXPECT_EQ(parse_duration("0"), milliseconds(0));
  EXPECT_EQ(parse_duration("500ms"), milliseconds(500));
  EXPECT_EQ(parse_duration("30s"), milliseconds(30000));
  EXPECT_EQ(parse_duration("5m"), milliseconds(300000));
  EXPECT_EQ(parse_duration("1h"), milliseconds(3600000));
  EXPECT_EQ(parse_duration("1h30m"), milliseconds(5400000));
}

// The CLI's spellings, spaces and decimals: the one grammar of daemon/time.
TEST(Duration, ParsesTheSpellingsTheCliReads) {
  EXPECT_EQ(parse_duration("10min"), milliseconds(600000));
  EXPECT_EQ(parse_duration("1.5s"), milliseconds(1500));
  EXPECT_EQ(parse_duration("1 s"), milliseconds(1000));
  EXPECT_EQ(parse_duration(" 1h 30min "), milliseconds(5400000));
  EXPECT_EQ(parse_duration("2 Days"), milliseconds(2LL * 86400 * 1000));
  EXPECT_EQ(parse_duration("1w"), kMaxDuration);
  EXPECT_EQ(parse_duration("1000us"), milliseconds(1));
}

void expect_duration_refused(const std::string& text, const std::string& needle) {
  try {
    (void)parse_duration(text);
    ADD_FAILURE() << "accepted '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Duration, RefusesABareNumberSayingToAddAUnit) {
  expect_duration_refused("10", "a unit is missing after 10: add one, e.g. 10s");
  expect_duration_refused("5", "a unit is missing after 5: add one, e.g. 5s");
  expect_duration_refused("1h30", "a unit is missing after 30: add one, e.g. 30s");
}

TEST(Duration, RefusesWhatIsFinerThanAMillisecond) {
  for (const char* fine : {"1500us", "0.5ms", "1.0001s"}) {
    expect_duration_refused(fine, "finer than a millisecond");
  }
}

TEST(Duration, RejectsBadTextWithTheAcceptedForms) {
  for (const char* bad :
       {"", "5", "-1s", "1.5us", "1.s", "10x", "s", "1 fortnight", "99999999999h"}) {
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
// A duration of several parts is summed: the sum, not only each part, is bounded, and every
// accepted duration reads back from format_duration.
TEST(Duration, RejectsASumPastTheLargestDuration) {
  EXPECT_EQ(parse_duration("100h68h"), kMaxDuration);
  EXPECT_EQ(parse_duration(format_duration(parse_duration("167h59m59s999ms"))),
            kMaxDuration - std::chrono::milliseconds(1));
  std::string sum_1200;
  for (int i = 0; i < 1200; ++i) {
    sum_1200 += "2147483647h";
  }
  for (const std::string& bad : {std::string("2147483647h7483647h"), std::string("168h1ms"),
                                 std::string("100h100h"), sum_1200}) {
    try {
      (void)parse_duration(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("longer than the maximum of 168h"), std::string::npos)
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

// "200000h" made the health deadline a negative 32-bit number of seconds and the daemon
// busy-looped; "2147483647h" x 1200 overflowed the sum. Both are refused, stating the maximum.
TEST(Duration, RejectsDurationsAboveTheMaximumWithoutOverflow) {
  EXPECT_EQ(parse_duration("168h"), kMaxDuration);
  EXPECT_EQ(parse_duration("167h59m59s1000ms"), kMaxDuration);
  std::string sum;
  for (int i = 0; i < 1200; ++i) sum += "2147483647h";
  for (const std::string& bad :
       {std::string("200000h"), std::string("168h1ms"), std::string("10081m"),
        std::string("604800001ms"), std::string("99999999999999999999ms"), sum}) {
    try {
      const auto parsed = parse_duration(bad);
      ADD_FAILURE() << "accepted '" << bad.substr(0, 40) << "' as " << parsed.count() << " ms";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("maximum of 168h (7 days)"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(format_duration(kMaxDuration), "168h");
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
  EXPECT_EQ(config.devices[1].method, estimator::Method::kPaper);
  EXPECT_DOUBLE_EQ(config.thresholds.cycle.max_current_fraction_warn, 0.8);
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
  // A float where an integer belongs is refused by type before toml++ converts it (2e32 does
  // not fit an int64: undefined behaviour under UBSan, tests/fuzz/corpus/config).
  expect_rejected("[dds]\ndomain = 2e32\n" + device, "dds.domain: must be a integer");
  expect_rejected("[daemon]\nrunner = \"magic\"\n" + device,
                  "bad.toml: daemon.runner: must be \"estimator\" or \"synthetic\", not \"magic\"");
  expect_rejected(device + "method = \"x\"\n",
                  "bad.toml: device a.method: must be \"default\" or \"paper\", not \"x\"");
  expect_rejected("[[device]]\nmodel = \"two-link\"\n", "device[0].id");
  expect_rejected(device + device, "used twice");
  expect_rejected("[[device]]\nid = \"a\"\nmodel = \"two-link\"\nseed = -3\n", "seed");
  expect_rejected("[thresholds]\nmax_current_fraction_warn = -1\n" + device,
                  "max_current_fraction_warn");
  expect_rejected("[storage]\ntrace_max_age_days = -1\n" + device, "storage.trace_max_age_days");
  expect_rejected("[storage]\ncycle_max_age_days = \"1d\"\n" + device,
                  "storage.cycle_max_age_days");
  expect_rejected("[storage]\nretention_interval = \"1 fortnight\"\n" + device,
                  "storage.retention_interval");
  expect_rejected("[storage]\nretention_interval = \"8d\"\n" + device,
                  "storage.retention_interval");
  expect_rejected("this is = = not toml", "TOML syntax error");
  expect_rejected("[daemon]\ncycles = 1\n", "no device configured");
}

// Runner and method are parsed when read: the config holds enums, --runner is read alike.
TEST(Config, ScheduleReadsTheCheckAndCalibrationIntervals) {
  const std::string device = "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n";
  const auto embedded = parse_config(embedded_config(), "embedded");
  EXPECT_EQ(embedded.check_interval, milliseconds(0));  // no checks: every cycle calibrates

  auto real = parse_config(
      "[schedule]\ncalibration_interval = \"24h\"\ncheck_interval = \"10min\"\n" + device,
      "real.toml");
  validate(real);
  EXPECT_EQ(real.interval, milliseconds(24 * 3600000));
  EXPECT_EQ(real.check_interval, milliseconds(600000));

  // schedule.interval is the calibration interval under its older name.
  auto old =
      parse_config("[schedule]\ninterval = \"2h\"\ncheck_interval = \"5m\"\n" + device, "old.toml");
  validate(old);
  EXPECT_EQ(old.interval, milliseconds(7200000));
  EXPECT_EQ(old.check_interval, milliseconds(300000));

  expect_rejected("[schedule]\ninterval = \"1h\"\ncalibration_interval = \"2h\"\n" + device,
                  "give one of them");
  expect_rejected("[schedule]\ncheck_interval = \"10\"\n" + device, "schedule.check_interval");
  expect_rejected("[schedule]\ncalibration_interval = \"daily\"\n" + device,
                  "schedule.calibration_interval");
  expect_rejected("[schedule]\ncalibration_interval = \"1h\"\ncheck_interval = \"1h\"\n" + device,
                  "must be shorter than the calibration interval");
  expect_rejected("[schedule]\ninterval = \"0\"\ncheck_interval = \"1s\"\n" + device,
                  "schedule.check_interval");
  // --interval is applied before validate(): a check interval it undercuts is refused then.
  auto flagged = parse_config("[schedule]\ncheck_interval = \"5m\"\n" + device, "flag.toml");
  flagged.interval = milliseconds(60000);
  EXPECT_THROW(validate(flagged), std::invalid_argument);
}

TEST(Config, RunnerAndMethodAreParsedWhenRead) {
  const auto config = parse_config(
      "[daemon]\nrunner = \"synthetic\"\n[[device]]\nid = \"a\"\nmodel = \"two-link\"\n"
      "method = \"paper\"\n[[device]]\nid = \"b\"\nmodel = \"two-link\"\n",
      "kinds.toml");
  EXPECT_EQ(config.runner, RunnerKind::kSynthetic);
  EXPECT_EQ(config.devices[0].method, estimator::Method::kPaper);
  EXPECT_EQ(config.devices[1].method, estimator::Method::kDefault);
  EXPECT_EQ(parse_config(embedded_config(), "embedded").runner, RunnerKind::kEstimator);
  EXPECT_EQ(parse_runner("estimator", "flags"), RunnerKind::kEstimator);
  for (const RunnerKind runner : {RunnerKind::kEstimator, RunnerKind::kSynthetic}) {
    EXPECT_EQ(parse_runner(to_string(runner), "flags"), runner);
  }
  try {
    (void)parse_runner("Synthetic", "flags");
    ADD_FAILURE() << "accepted 'Synthetic'";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "flags: daemon.runner: must be \"estimator\" or \"synthetic\", not \"Synthetic\"");
  }
}

TEST(Config, PaceIsTheDaemonsDefaultUnlessTheDeviceSetsItsOwn) {
  const auto embedded = parse_config(embedded_config(), "embedded");
  EXPECT_EQ(embedded.pace, pace::PaceSettings{});
  EXPECT_EQ(pace_for(embedded, embedded.devices[0]).mode, pace::PaceMode::kNone);

  const auto config = parse_config(
      "[daemon]\npace = \"realtime\"\npace_priority = 50\npace_max_miss_fraction = 0.05\n"
      "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n"
      "[[device]]\nid = \"b\"\nmodel = \"two-link\"\npace = \"none\"\n",
      "pace.toml");
  EXPECT_EQ(config.pace.mode, pace::PaceMode::kRealtime);
  EXPECT_FALSE(config.devices[0].pace.has_value());
  const auto a = pace_for(config, config.devices[0]);
  EXPECT_EQ(a.mode, pace::PaceMode::kRealtime);
  EXPECT_EQ(a.priority, 50);
  EXPECT_DOUBLE_EQ(a.max_miss_fraction, 0.05);
  EXPECT_EQ(pace_for(config, config.devices[1]).mode, pace::PaceMode::kNone);

  for (const auto& [text, message] : std::map<std::string, std::string>{
           {"[daemon]\npace = \"fast\"\n",
            "bad.toml: daemon.pace: must be \"none\" or \"realtime\", not \"fast\""},
           {"[daemon]\npace_priority = 0\n",
            "bad.toml: daemon.pace_priority: must be a SCHED_FIFO priority, 1..99"},
           {"[daemon]\npace_max_miss_fraction = 1.5\n",
            "bad.toml: daemon.pace_max_miss_fraction: must be a fraction of the deadlines, 0..1"},
           {"[[device]]\nid = \"a\"\nmodel = \"two-link\"\npace = \"RealTime\"\n",
            "bad.toml: device a.pace: must be \"none\" or \"realtime\", not \"RealTime\""}}) {
    try {
      (void)parse_config(text, "bad.toml");
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(e.what(), message);
    }
  }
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

// [dds.security]: six absolute paths of readable files, each missing one named with its key;
// the participant's properties select Fast DDS's three builtin plugins on those files.
TEST(Config, DdsSecurityTableNamesMissingFilesAndSetsThePlugins) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("gravitas-security-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const char* keys[] = {"identity_ca",    "certificate", "private_key",
                        "permissions_ca", "governance",  "permissions"};
  std::string table = "[dds.security]\n";
  for (const char* key : keys) {
    const auto file = dir / (std::string(key) + ".pem");
    std::ofstream(file) << "x";
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
    table += std::string(key) + " = \"" + file.string() + "\"\n";
  }
  const auto config = parse_config(table, "secure.toml");
  ASSERT_TRUE(config.network.security);
  EXPECT_EQ(config.network.security->private_key, (dir / "private_key.pem").string());
  const auto qos = dds::participant_qos(config.network, "test");
  std::map<std::string, std::string> properties;
  for (const auto& property : qos.properties().properties()) {
    properties[property.name()] = property.value();
  }
  EXPECT_EQ(properties["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(properties["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(properties["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.private_key"],
            "file://" + (dir / "private_key.pem").string());
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + (dir / "permissions.pem").string());
  const auto plain = dds::participant_qos(dds::NetworkSettings{}, "plain");
  for (const auto& property : plain.properties().properties()) {
    EXPECT_NE(property.name().rfind("dds.sec.", 0), 0U) << property.name();
  }

  const auto refused = [&](const std::string& text, const std::string& needle) {
    try {
      (void)parse_config(text, "secure.toml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fs::remove(dir / "governance.pem");
  refused(table, "secure.toml: dds.security.governance: file '" +
                     (dir / "governance.pem").string() + "' does not exist");
  std::ofstream(dir / "governance.pem") << "x";
  const auto without = [&](const std::string& key) {
    std::string text;
    std::istringstream lines(table);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(key + " =", 0) != 0) text += line + "\n";
    }
    return text;
  };
  refused(without("permissions"), "dds.security.permissions: missing");
  fs::permissions(dir / "private_key.pem", fs::perms::group_read, fs::perm_options::add);
  refused(table, "dds.security.private_key: file '" + (dir / "private_key.pem").string() +
                     "' is accessible to group or others (chmod 600 it");
  fs::permissions(dir / "private_key.pem", fs::perms::group_read, fs::perm_options::remove);
  refused(table + "token = \"x\"\n", "dds.security.token: unknown key");
  refused("[dds.security]\nidentity_ca = \"identity_ca.pem\"\n",
          "dds.security.identity_ca: 'identity_ca.pem' is not an absolute path");
  refused("[dds]\nsecurity = 1\n", "dds.security: must be a table");
  fs::remove_all(dir);
}

// inf and other thresholds no cycle can reach were accepted; so were ages of 1e300 days.
TEST(Config, RejectsNonFiniteAndOutOfRangeNumbers) {
  const std::string device = "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n";
  for (const char* key : {"max_current_fraction_warn", "gain_ci95_halfwidth_warn_percent",
                          "offset_ci95_halfwidth_warn_deg"}) {
    for (const char* value : {"inf", "-inf", "nan", "0", "-1", "1e300"}) {
      expect_rejected(std::string("[thresholds]\n") + key + " = " + value + "\n" + device,
                      std::string("thresholds.") + key + ": must be a number in (0, ");
    }
    expect_rejected(std::string("[thresholds]\n") + key + " = \"1\"\n" + device,
                    std::string("thresholds.") + key + ": must be a number");
  }
  expect_rejected("[thresholds]\nmax_current_fraction_warn = 1.5\n" + device, "(0, 1]");
  for (const char* value : {"inf", "nan", "1e300", "-0.5"}) {
    expect_rejected(std::string("[storage]\nverdict_max_age_days = ") + value + "\n" + device,
                    "storage.verdict_max_age_days: must be a number of days in [0, 36525]");
  }
  expect_rejected("[schedule]\njitter = nan\n" + device, "schedule.jitter");
  expect_rejected("[schedule]\ninterval = \"200000h\"\n" + device, "maximum of 168h");
  expect_rejected("[schedule]\ncycle_timeout = \"169h\"\n" + device, "schedule.cycle_timeout");
  // The ends of the ranges are accepted.
  const auto ok = parse_config(
      "[thresholds]\nmax_current_fraction_warn = 1.0\ngain_ci95_halfwidth_warn_percent = 100\n"
      "offset_ci95_halfwidth_warn_deg = 90\n[storage]\ntrace_max_age_days = 36525\n"
      "[schedule]\ninterval = \"168h\"\n" +
          device,
      "ok.toml");
  EXPECT_EQ(ok.interval, kMaxDuration);
}

// --config /dev/zero was read until memory ran out.
TEST(Config, RefusesNonRegularAndOversizedFiles) {
  const auto error_of = [](const std::string& path) {
    try {
      (void)load_config_file(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = error_of("/dev/zero");
  EXPECT_NE(e.find("config file '/dev/zero': is not a regular file"), std::string::npos) << e;
  const std::string big = ::testing::TempDir() + "/big-config.toml";
  std::ofstream(big) << std::string((1 << 20) + 1, '#');
  e = error_of(big);
  EXPECT_NE(e.find(big), std::string::npos) << e;
  EXPECT_NE(e.find("larger than the limit of 1 MiB"), std::string::npos) << e;
  const std::string fits = ::testing::TempDir() + "/fits-config.toml";
  std::ofstream(fits) << "[[device]]\nid = \"a\"\nmodel = \"two-link\"\n"
                      << std::string((1 << 20) - 100, '#');
  EXPECT_EQ(load_config_file(fits).devices.size(), 1U);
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

// Without --config the daemon reads the build's <sysconfdir>/gravitas/gravitasd.toml when it is
// there (the Debian package's conffile), else the embedded default; --config always wins.
TEST(Config, DefaultFileIsTheInstalledConffile) {
  EXPECT_EQ(default_config_path(), GRAVITAS_TEST_DEFAULT_CONFIG_PATH);
  EXPECT_EQ(std::filesystem::path(default_config_path()).filename(), "gravitasd.toml");
}

TEST(Config, ConfigFlagWinsOverThePresentDefaultFile) {
  const std::string present = ::testing::TempDir() + "/present-default.toml";
  std::ofstream(present) << "[daemon]\n";
  EXPECT_EQ(config_file_to_read("", present), present);
  EXPECT_EQ(config_file_to_read("/srv/mine.toml", present), "/srv/mine.toml");
  const std::string absent = ::testing::TempDir() + "/absent-default.toml";
  std::filesystem::remove(absent);
  EXPECT_EQ(config_file_to_read("", absent), "");
  EXPECT_EQ(config_file_to_read("/srv/mine.toml", absent), "/srv/mine.toml");
  // A path through a regular file cannot exist: the embedded default, as for an absent file.
  EXPECT_EQ(config_file_to_read("", present + "/gravitasd.toml"), "");
}

TEST(Config, ADefaultFileThatCannotBeReadIsAnErrorNotTheEmbeddedDefault) {
  // A directory (or a dangling link) where the file should be is picked and then refused.
  const std::string dir = ::testing::TempDir() + "/default-is-a-directory.toml";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(config_file_to_read("", dir), dir);
  EXPECT_THROW((void)load_config_file(dir, "fix it"), std::invalid_argument);
  const std::string dangling = ::testing::TempDir() + "/dangling-default.toml";
  std::filesystem::remove(dangling);
  std::filesystem::create_symlink(::testing::TempDir() + "/nowhere.toml", dangling);
  EXPECT_EQ(config_file_to_read("", dangling), dangling);
  try {
    (void)load_config_file(dangling, "fix it, or move it away");
    ADD_FAILURE() << "a dangling default file was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dangling), std::string::npos) << what;
    EXPECT_NE(what.find("move it away"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace gravitas::daemon::service
