// Real Fast DDS participants on loopback (each test its own domain): health with late joiners,
// the ROS 2 diagnostics twin, results, progress, liveliness, the command round trip.

#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/command_server.hpp"
#include "daemon/dds/conversions.hpp"
#include "daemon/dds/daemon_publisher.hpp"
#include "daemon/dds/health_view.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "daemon/service/health_assessment.hpp"
#include "diagnostics/health.hpp"
#include "diagnostics/monitor.hpp"
#include "idl/ros2_diagnosticsPubSubTypes.h"

namespace gravitas::daemon::dds {
namespace {

using std::chrono::milliseconds;

estimator::CalibrationResult two_link_result(
    estimator::JointStatus joint2 = estimator::JointStatus::kConverged) {
  estimator::CalibrationResult result;
  result.device = "two-link";
  result.seed = 3;
  result.method = "default";
  result.status = "ok";
  result.sim_time_s = 40.0;
  for (int j = 1; j <= 2; ++j) {
    estimator::JointResult joint;
    joint.joint = j;
    joint.status = j == 2 ? joint2 : estimator::JointStatus::kConverged;
    joint.gain_deg_per_v = j == 1 ? -7.638 : -9.052;
    joint.offset_deg = j == 1 ? -17.544 : 26.299;
    joint.gain_ci95_deg_per_v = {joint.gain_deg_per_v - 0.005, joint.gain_deg_per_v + 0.005};
    joint.offset_ci95_deg = {joint.offset_deg - 0.05, joint.offset_deg + 0.05};
    joint.max_current_fraction = 0.4;
    result.joints.push_back(joint);
  }
  return result;
}

service::HealthRecord record_for(const std::string& device, std::uint64_t cycle,
                                 const estimator::CalibrationResult& result) {
  const auto model = diagnostics::make_diagnostics_model("two-link", 2);
  diagnostics::DiagnosticsData data;
  service::HealthRecord record;
  record.verdict = diagnostics::assess(model, data, device, result);
  record.model = result.device;
  record.cycle = cycle;
  record.stamp_ns = 1700000000123456789;
  record.results = result.joints;
  return record;
}

std::vector<gravitas::msg::JointHealth> health_for(
    const std::string& device, std::uint64_t cycle,
    estimator::JointStatus joint2 = estimator::JointStatus::kConverged) {
  return service::to_samples(record_for(device, cycle, two_link_result(joint2)),
                             service::StoreStatus{});
}

template <typename Sample, typename Done>
std::vector<Sample> collect(SampleReader<Sample>& reader, Done done,
                            milliseconds timeout = milliseconds(8000)) {
  std::vector<Sample> all;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done(all) && std::chrono::steady_clock::now() < deadline) {
    for (auto& s : reader.wait_and_take(milliseconds(50))) {
      all.push_back(std::move(s));
    }
  }
  return all;
}

TEST(HealthSamples, OnePerJointWithTheVerdictAndTheEstimates) {
  auto health = health_for("hand-1", 1);
  ASSERT_EQ(health.size(), 2U);
  EXPECT_EQ(health[0].level(), 0);
  EXPECT_EQ(health[0].device_id(), "hand-1");
  EXPECT_EQ(health[0].joint(), 1);
  EXPECT_EQ(health[0].model(), "two-link");
  EXPECT_EQ(health[0].cycle(), 1U);
  EXPECT_EQ(health[0].stamp_ns(), 1700000000123456789);
  EXPECT_EQ(health[0].calibration_status(), "converged");
  EXPECT_EQ(health[0].store_state(), "ok");
  EXPECT_EQ(health[0].estimates()[0].name(), "gain_deg_per_v");
  EXPECT_DOUBLE_EQ(health[0].estimates()[0].value(), -7.638);
  EXPECT_DOUBLE_EQ(health[0].estimates()[0].ci95_low(), -7.643);
  health = health_for("hand-1", 1, estimator::JointStatus::kDiverged);
  EXPECT_EQ(health[1].level(), 2);
  EXPECT_EQ(health[1].calibration_status(), "diverged");
  EXPECT_NE(health[1].message().find("diverged"), std::string::npos);
  // Gravity cannot test an unobservable joint: no fault of the device, so OK with its reason.
  health = health_for("hand-1", 1, estimator::JointStatus::kUnobservable);
  EXPECT_EQ(health[1].level(), 0);
  EXPECT_NE(health[1].message().find("unobservable"), std::string::npos);

  auto wide = two_link_result();
  wide.joints[0].offset_ci95_deg = {-18.5, -16.5};
  health = service::to_samples(record_for("d", 1, wide), service::StoreStatus{});
  EXPECT_EQ(health[0].level(), 1);
  EXPECT_NE(health[0].message().find("offset uncertain"), std::string::npos);
}

TEST(HealthSamples, CarryTheHypothesesAndTrendOfTheVerdict) {
  service::HealthRecord record = record_for("hand-1", 7, two_link_result());
  diagnostics::JointHealth& j2 = record.verdict.joints[1];
  j2.level = diagnostics::Level::kWarn;
  j2.message = "gain drifting";
  j2.hypotheses.push_back(
      {plant::FaultKind::kSensorGain, 2, 0.8, {{"cusum_up(gain_deg_per_v)", 9.5, 5.0}}});
  j2.trend = diagnostics::Trend{"gain_deg_per_v", 0.01, 0.5, 12.0};
  const auto health = service::to_samples(record, service::StoreStatus{});
  EXPECT_EQ(health[0].level(), 0);  // joint 1 untouched
  EXPECT_TRUE(health[0].hypotheses().empty());
  EXPECT_TRUE(health[0].trend().empty());
  EXPECT_EQ(health[1].level(), 1);
  EXPECT_EQ(health[1].message(), "gain drifting");
  ASSERT_EQ(health[1].hypotheses().size(), 1U);
  EXPECT_EQ(health[1].hypotheses()[0].kind(), "sensor_gain");
  EXPECT_EQ(health[1].hypotheses()[0].evidence(), "cusum_up(gain_deg_per_v) = 9.5 (threshold 5)");
  ASSERT_EQ(health[1].trend().size(), 1U);
  EXPECT_DOUBLE_EQ(health[1].trend()[0].cycles_to_limit(), 12.0);
}

TEST(HealthSamples, ADeviceThatCannotBeCalibratedIsOneErrorRecordUntilItsJointsAreKnown) {
  service::DeviceConfig config{"d", "two-link", 1, estimator::Method::kDefault, std::nullopt};
  const auto fresh = service::device_error_record(config, {}, 0, 0, "model did not load", 5);
  auto health = service::to_samples(fresh, service::StoreStatus{});
  ASSERT_EQ(health.size(), 1U);
  EXPECT_EQ(health[0].joint(), 0);
  EXPECT_EQ(health[0].level(), 2);
  EXPECT_EQ(health[0].calibration_status(), "error");
  EXPECT_EQ(health[0].message(), "model did not load");
  // After a cycle, a failure keeps the last estimates.
  const auto after = service::device_error_record(config, record_for("d", 3, two_link_result()), 2,
                                                  4, "cycle 4 failed: boom", 9);
  health = service::to_samples(after, service::StoreStatus{});
  ASSERT_EQ(health.size(), 2U);
  EXPECT_EQ(health[1].level(), 2);
  EXPECT_EQ(health[1].cycle(), 4U);
  EXPECT_EQ(health[1].calibration_status(), "converged");
  EXPECT_DOUBLE_EQ(health[1].estimates()[0].value(), -9.052);
}

TEST(Conversions, DiagnosticsFollowTheRosMessage) {
  const auto array = to_diagnostics(health_for("hand-7", 4, estimator::JointStatus::kSaturated),
                                    1700000000123456789);
  EXPECT_EQ(array.header().stamp().sec(), 1700000000);
  EXPECT_EQ(array.header().stamp().nanosec(), 123456789U);
  ASSERT_EQ(array.status().size(), 2U);
  EXPECT_EQ(array.status()[0].level(), 0);
  EXPECT_EQ(array.status()[1].level(), 2);
  EXPECT_EQ(array.status()[1].hardware_id(), "hand-7");
  EXPECT_EQ(array.status()[1].name(), "gravitas: hand-7 joint 2");
  std::map<std::string, std::string> values;
  for (const auto& kv : array.status()[0].values()) {
    values[kv.key()] = kv.value();
  }
  EXPECT_EQ(values.at("gain_deg_per_v"), "-7.638");
  EXPECT_EQ(values.at("offset_deg"), "-17.544");
  EXPECT_EQ(values.at("cycle"), "4");
  EXPECT_EQ(std::stod(values.at("gain_deg_per_v.ci95_low")), -7.643);
  // The registered type name is what ROS 2 looks for.
  diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType type;
  EXPECT_STREQ(type.getName(), "diagnostic_msgs::msg::dds_::DiagnosticArray_");
}

TEST(Conversions, ResultCarriesEveryField) {
  auto result = two_link_result();
  result.joints[1].reason = "because";
  result.joints[1].polynomial = {1.0, 2.0, 3.0};
  const auto msg = to_msg(result, CycleStamp{"hand-1", 9, 42});
  EXPECT_EQ(msg.device_id(), "hand-1");
  EXPECT_EQ(msg.model(), "two-link");
  EXPECT_EQ(msg.cycle(), 9U);
  ASSERT_EQ(msg.joints().size(), 2U);
  EXPECT_EQ(msg.joints()[1].reason(), "because");
  EXPECT_EQ(msg.joints()[1].polynomial().size(), 3U);
  EXPECT_DOUBLE_EQ(msg.joints()[0].gain_ci95_high_deg_per_v(), -7.633);
  EXPECT_TRUE(std::isnan(msg.joints()[0].inertia_kg_m2()));
}

TEST(DdsLoopback, HealthReachesReadersAndLateJoiners) {
  constexpr int kDomain = 171;
  Participant daemon(kDomain, NetworkSettings{}, "test-daemon");
  TopicSettings settings;
  settings.health_deadline = milliseconds(5000);
  DaemonPublisher publisher(daemon, settings);

  Participant early_p(kDomain, NetworkSettings{}, "test-early");
  SampleReader<gravitas::msg::JointHealth> early(early_p, Channel::kHealth);
  SampleReader<diagnostic_msgs::msg::dds_::DiagnosticArray_> diagnostics(early_p,
                                                                         Channel::kDiagnostics);
  SampleReader<gravitas::msg::CalibrationResult> results(early_p, Channel::kCalibrationResult);

  // Wait for discovery before publishing, so the early reader sees live samples.
  collect(early, [&](const auto&) { return early.events().matched_writers > 0; });
  EXPECT_EQ(publisher.publish_result(to_msg(two_link_result(), CycleStamp{"hand-1", 1, 1})), "");
  EXPECT_EQ(publisher.publish_health(health_for("hand-1", 1)), "");
  EXPECT_EQ(publisher.publish_health(health_for("hand-2", 1, estimator::JointStatus::kDiverged)),
            "");

  const auto got = collect(early, [](const auto& all) { return all.size() >= 4; });
  std::set<std::pair<std::string, int>> keys;
  for (const auto& h : got) {
    keys.insert({h.device_id(), h.joint()});
  }
  EXPECT_EQ(keys.size(), 4U);

  const auto arrays = collect(
      diagnostics, [](const auto& all) { return !all.empty() && all.back().status().size() == 4; });
  ASSERT_FALSE(arrays.empty());
  EXPECT_EQ(arrays.back().status().size(), 4U);
  EXPECT_EQ(collect(results, [](const auto& all) { return !all.empty(); }).size(), 1U);

  // A reader that joins now gets the current state of every instance at once.
  Participant late_p(kDomain, NetworkSettings{}, "test-late");
  SampleReader<gravitas::msg::JointHealth> late(late_p, Channel::kHealth);
  const auto start = std::chrono::steady_clock::now();
  const auto late_got = collect(late, [](const auto& all) { return all.size() >= 4; });
  const auto took = std::chrono::steady_clock::now() - start;
  ASSERT_EQ(late_got.size(), 4U);
  for (const auto& h : late_got) {
    EXPECT_EQ(h.level(), h.device_id() == "hand-2" && h.joint() == 2 ? 2 : 0);
  }
  EXPECT_LT(std::chrono::duration_cast<milliseconds>(took).count(), 5000);
}

TEST(DdsQos, ResourceLimitsFollowTheFleet) {
  EXPECT_EQ(fleet_capacity(2, 12), (FleetSize{16, 16}));
  EXPECT_EQ(fleet_capacity(220, 520), (FleetSize{256, 1024}));
  EXPECT_THROW((void)fleet_capacity(std::size_t{1} << 21, 1), std::invalid_argument);
  TopicSettings settings;
  settings.fleet = fleet_capacity(220, 520);
  const auto health = writer_qos(Channel::kHealth, settings);
  EXPECT_EQ(health.resource_limits().max_instances, 1024);
  EXPECT_EQ(health.resource_limits().max_samples_per_instance, 1);
  EXPECT_EQ(health.resource_limits().max_samples, 1024);
  const auto results = reader_qos(Channel::kCalibrationResult, settings);
  EXPECT_EQ(results.resource_limits().max_instances, 256);
  EXPECT_EQ(results.resource_limits().max_samples, 256 * 16);
  // A client's reader (default settings) holds a larger fleet than any one daemon here.
  EXPECT_EQ(reader_qos(Channel::kHealth, TopicSettings{}).resource_limits().max_instances, 8192);
}

TEST(DdsLoopback, AWriteBeyondTheResourceLimitsIsReportedWithItsCause) {
  constexpr int kDomain = 212;
  Participant daemon(kDomain, NetworkSettings{}, "test-daemon");
  TopicSettings settings;
  settings.fleet = fleet_capacity(1, 1);  // 16 joints
  DaemonPublisher publisher(daemon, settings);
  for (int device = 0; device < 8; ++device) {
    EXPECT_EQ(publisher.publish_health(health_for("hand-" + std::to_string(device), 1)), "");
  }
  const auto error = publisher.publish_health(health_for("hand-8", 1));
  EXPECT_NE(error.find("writing health failed: "), std::string::npos) << error;
  // Fast DDS waits max_blocking_time for room among the instances, then times out.
  EXPECT_NE(error.find("resource limits are full"), std::string::npos) << error;
}

bool wait_until_lost(SampleReader<gravitas::msg::JointHealth>& reader, bool want_liveliness) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(8);
  while (std::chrono::steady_clock::now() < deadline) {
    reader.wait_and_take(milliseconds(100));
    const auto events = reader.events();
    if (want_liveliness ? (events.liveliness_changed && events.alive_writers == 0)
                        : SampleReader<gravitas::msg::JointHealth>::writers_lost(events)) {
      return true;
    }
  }
  return false;
}

TEST(DdsLoopback, ReadersNoticeAHungPublisherByItsLease) {
  constexpr int kDomain = 172;
  TopicSettings settings;
  settings.liveliness_lease = milliseconds(600);
  Participant reader_p(kDomain, NetworkSettings{}, "test-reader");
  SampleReader<gravitas::msg::JointHealth> reader(reader_p, Channel::kHealth, settings);
  Participant daemon(kDomain, NetworkSettings{}, "test-daemon");
  DaemonPublisher publisher(daemon, settings);
  EXPECT_EQ(publisher.publish_health(health_for("hand-1", 1)), "");
  ASSERT_EQ(collect(reader, [](const auto& all) { return all.size() >= 2; }).size(), 2U);
  // The publisher lives on but stops asserting liveliness, as a hung main loop would.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(wait_until_lost(reader, true));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, milliseconds(300));
}

TEST(DdsLoopback, ReadersNoticeAPublisherThatWentAway) {
  constexpr int kDomain = 175;
  Participant reader_p(kDomain, NetworkSettings{}, "test-reader");
  SampleReader<gravitas::msg::JointHealth> reader(reader_p, Channel::kHealth);
  {
    Participant daemon(kDomain, NetworkSettings{}, "test-daemon");
    DaemonPublisher publisher(daemon, TopicSettings{});
    EXPECT_EQ(publisher.publish_health(health_for("hand-1", 1)), "");
    ASSERT_EQ(collect(reader, [](const auto& all) { return all.size() >= 2; }).size(), 2U);
  }
  EXPECT_TRUE(wait_until_lost(reader, false));
}

TEST(DdsLoopback, CommandRoundTrip) {
  constexpr int kDomain = 173;
  Participant server_p(kDomain, NetworkSettings{}, "test-server");
  CommandServer server(server_p);
  Participant client_p(kDomain, NetworkSettings{}, "test-client");
  CommandClient client(client_p, "tester-1");
  ASSERT_TRUE(client.wait_for_server(milliseconds(8000)));

  std::atomic<bool> stop{false};
  std::thread responder([&] {
    while (!stop.load()) {
      pollfd fd{server.fd(), POLLIN, 0};
      ::poll(&fd, 1, 50);
      for (const auto& request : server.take()) {
        gravitas::msg::CommandReply reply;
        reply.client_id(request.client_id());
        reply.request_id(request.request_id());
        reply.accepted(request.command() == "get_state");
        reply.reason("echo " + request.command() + " " + request.device_id());
        EXPECT_EQ(server.reply(reply), "");
      }
    }
  });
  const auto ok = client.call("get_state", "hand-1", {}, "", milliseconds(5000));
  const auto no = client.call("nonsense", "", {}, "", milliseconds(5000));
  stop.store(true);
  responder.join();
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->accepted());
  EXPECT_EQ(ok->reason(), "echo get_state hand-1");
  ASSERT_TRUE(no);
  EXPECT_FALSE(no->accepted());
  EXPECT_EQ(no->request_id(), ok->request_id() + 1);
}

TEST(DdsLoopback, BadDomainAndAddressAreRefused) {
  EXPECT_THROW(Participant(233, NetworkSettings{}, "x"), std::invalid_argument);
  NetworkSettings bad;
  bad.peers = {"not-an-ip"};
  EXPECT_THROW(Participant(174, bad, "x"), std::invalid_argument);
}

TEST(HealthView, TableAndJsonShowEveryJoint) {
  const auto health = health_for("hand-1", 2, estimator::JointStatus::kDiverged);
  const std::string table = health_table(health);
  EXPECT_NE(table.find("DEVICE"), std::string::npos);
  EXPECT_NE(table.find("-7.6380 [-7.6430, -7.6330]"), std::string::npos) << table;
  EXPECT_NE(table.find("ERROR"), std::string::npos);
  const auto json = nlohmann::json::parse(health_json(health[1]));
  EXPECT_EQ(json["level"], "ERROR");
  EXPECT_EQ(json["joint"], 2);
  EXPECT_TRUE(json["estimates"][2]["value"].is_null());  // NaN becomes null
}

}  // namespace
}  // namespace gravitas::daemon::dds
