// A reduced scenario set through the real cycle and diagnostics code (the full library runs as
// `gravitas-harness run tests/scenarios/*.toml`): detection, delay, isolation, the self-test
// ERROR of a stuck sensor, tendon slack at its documented minimum (0.3 deg, seen only by the
// backlash probe), and the JSON contract.
#include "daemon/harness/harness_run.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "daemon/harness/harness_report.hpp"

namespace gravitas::daemon::harness {
namespace {

std::string scenario_path(const char* name) {
  return std::string(GRAVITAS_SCENARIO_DIR) + "/" + name;
}

TEST(HarnessRun, ReducedSetDetectsIsolatesAndReports) {
  const std::vector<Scenario> scenarios{
      load_scenario(scenario_path("two-link-j1-sensor_offset-high.toml")),
      load_scenario(scenario_path("two-link-j2-sensor_stuck.toml")),
      load_scenario(scenario_path("two-link-j1-tendon_slack-min.toml")),
  };
  HarnessOptions options;
  options.calibration = estimator::options_for(estimator::Method::kDefault);
  options.jobs = 2;
  const std::vector<ScenarioOutcome> out = run_scenarios(scenarios, options);
  ASSERT_EQ(out.size(), 3u);

  const FaultOutcome& offset = out[0].faults.at(0);
  EXPECT_TRUE(offset.detected);
  EXPECT_LE(offset.delay_cycles, 2);
  EXPECT_EQ(offset.isolated_kind, plant::FaultKind::kSensorOffset);
  EXPECT_EQ(offset.isolated_joint, 1);

  const FaultOutcome& stuck = out[1].faults.at(0);
  EXPECT_TRUE(stuck.detected);
  EXPECT_EQ(stuck.delay_cycles, 0);
  EXPECT_EQ(stuck.level, diagnostics::Level::kError);
  EXPECT_EQ(stuck.isolated_kind, plant::FaultKind::kSensorStuck);
  EXPECT_EQ(stuck.isolated_joint, 2);
  EXPECT_EQ(stuck.self_test_cause, estimator::FailureCause::kSensorStuck);
  EXPECT_EQ(offset.self_test_cause, estimator::FailureCause::kNone);  // a drift, not a self-test

  const FaultOutcome& slack = out[2].faults.at(0);
  EXPECT_TRUE(slack.detected);
  EXPECT_LE(slack.delay_cycles, 2);
  EXPECT_EQ(slack.isolated_kind, plant::FaultKind::kTendonSlack);
  EXPECT_EQ(slack.isolated_joint, 1);

  for (const ScenarioOutcome& o : out) {
    EXPECT_EQ(o.healthy_joint_cycles, 48) << o.scenario.file;
    EXPECT_EQ(o.false_alarms, 0) << o.scenario.file;
  }

  const nlohmann::json j = nlohmann::json::parse(report_json(out).dump());
  for (const char* key : {"file", "seed", "cycles", "healthy_joint_cycles", "false_alarms"}) {
    EXPECT_TRUE(j["scenarios"][0].contains(key)) << key;
  }
  for (const char* key : {"joint", "kind", "onset_cycle", "detected", "detected_cycle",
                          "delay_cycles", "isolated_kind", "isolated_joint"}) {
    EXPECT_TRUE(j["scenarios"][0]["faults"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["scenarios"][1]["faults"][0]["kind"], "sensor_stuck");
  EXPECT_EQ(j["scenarios"][1]["faults"][0]["self_test_cause"], "sensor_stuck");
  EXPECT_EQ(j["scenarios"][0]["faults"][0]["self_test_cause"], "none");
  EXPECT_DOUBLE_EQ(j["summary"]["detection_rate"].get<double>(), 1.0);
  EXPECT_TRUE(j["summary"]["confusion"].contains("sensor_offset"));
  EXPECT_EQ(j["summary"]["detection_by_kind"]["tendon_slack"]["detected"], 1);
}

}  // namespace
}  // namespace gravitas::daemon::harness
