// The fault tracker on real SQLite files: verdicts open, escalate, lower and clear events; a new
// tracker on the reopened file (a restarted daemon) continues the open ones.
#include "daemon/store/fault_tracker.hpp"

#include <gtest/gtest.h>

#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

constexpr double kT0 = 1.7e9;

JointCondition condition(int joint, Severity severity, const std::string& kind = "sensor_stuck",
                         double confidence = 0.9) {
  return {.joint = joint,
          .severity = severity,
          .kind = kind,
          .confidence = confidence,
          .evidence = {{"message", "joint " + std::to_string(joint)}}};
}

std::vector<FaultEvent> all_faults(const HistoryReader& store) { return store.faults({}); }

TEST(FaultTracker, VerdictsOpenEscalateLowerAndClearOneEventPerJoint) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  store.register_device({.device_id = "hand-1", .model = "two-link", .first_seen_unix_s = kT0});
  FaultTracker tracker(store);

  auto changes = tracker.update(store, "hand-1", std::nullopt, kT0,
                                {condition(1, Severity::kOk), condition(2, Severity::kWarn)});
  EXPECT_EQ(changes.opened, 1);
  changes = tracker.update(store, "hand-1", std::nullopt, kT0 + 1,
                           {condition(1, Severity::kOk), condition(2, Severity::kWarn)});
  EXPECT_EQ(changes.opened + changes.escalated + changes.cleared, 0);
  changes = tracker.update(store, "hand-1", std::nullopt, kT0 + 2,
                           {condition(2, Severity::kError, "tendon_break", 0.7)});
  EXPECT_EQ(changes.escalated, 1);
  // STALE is no evidence either way.
  changes =
      tracker.update(store, "hand-1", std::nullopt, kT0 + 3, {condition(2, Severity::kStale)});
  EXPECT_EQ(changes.opened + changes.escalated + changes.cleared, 0);
  changes = tracker.update(store, "hand-1", std::nullopt, kT0 + 4,
                           {condition(2, Severity::kWarn, "x", 0.4)});
  EXPECT_EQ(changes.escalated, 1);

  auto events = all_faults(store);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].joint, 2);
  EXPECT_EQ(events[0].kind, "sensor_stuck");  // named when it opened
  EXPECT_EQ(events[0].severity, Severity::kWarn);
  EXPECT_DOUBLE_EQ(events[0].confidence, 0.4);
  EXPECT_DOUBLE_EQ(events[0].opened_unix_s, kT0);
  EXPECT_EQ(events[0].escalated_unix_s, kT0 + 4);
  EXPECT_TRUE(events[0].is_open());

  changes = tracker.update(store, "hand-1", std::nullopt, kT0 + 5, {condition(2, Severity::kOk)});
  EXPECT_EQ(changes.cleared, 1);
  events = all_faults(store);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].cleared_unix_s, kT0 + 5);
  EXPECT_TRUE(tracker.open().empty());
}

TEST(FaultTracker, ARestartedTrackerContinuesTheOpenEventsWithoutDuplicates) {
  test::TempDir dir;
  {
    auto store = HistoryWriter::open_writer(dir.file("h.db"));
    store.register_device({.device_id = "a", .model = "two-link", .first_seen_unix_s = kT0});
    store.register_device({.device_id = "b", .model = "two-link", .first_seen_unix_s = kT0});
    FaultTracker tracker(store);
    (void)tracker.update(store, "a", std::nullopt, kT0, {condition(2, Severity::kError)});
    (void)tracker.update(store, "b", std::nullopt, kT0, {condition(1, Severity::kWarn)});
  }
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  FaultTracker tracker(store);
  ASSERT_EQ(tracker.open().size(), 2U);
  // The same level again: nothing new; a change: the continued event is escalated.
  auto changes =
      tracker.update(store, "a", std::nullopt, kT0 + 10, {condition(2, Severity::kError)});
  EXPECT_EQ(changes.opened + changes.escalated + changes.cleared, 0);
  changes = tracker.update(store, "b", std::nullopt, kT0 + 10, {condition(1, Severity::kError)});
  EXPECT_EQ(changes.escalated, 1);
  EXPECT_EQ(changes.opened, 0);
  changes = tracker.update(store, "a", std::nullopt, kT0 + 20, {condition(2, Severity::kOk)});
  EXPECT_EQ(changes.cleared, 1);

  const auto events = all_faults(store);
  ASSERT_EQ(events.size(), 2U);
  for (const auto& event : events) {
    EXPECT_EQ(event.is_open(), event.device_id == "b") << event.device_id;
  }
}

}  // namespace
}  // namespace gravitas::daemon::store
