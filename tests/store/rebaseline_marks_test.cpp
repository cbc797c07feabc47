// Re-baseline marks on a real SQLite file: a mark closes the open events it covers with the
// operator's reason, leaves the others open, is listed back oldest first, and the fault tracker
// opens a fresh event on the next bad verdict.
#include "daemon/store/rebaseline_marks.hpp"

#include <gtest/gtest.h>

#include "daemon/store/fault_tracker.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

constexpr double kT0 = 1.7e9;

FaultFilter open_only() {
  FaultFilter f;
  f.open_only = true;
  return f;
}

JointCondition bad(int joint) {
  return {.joint = joint,
          .severity = Severity::kWarn,
          .kind = "sensor_offset",
          .confidence = 0.8,
          .evidence = nlohmann::json::object()};
}

TEST(RebaselineMarks, AMarkClosesTheJointsOpenEventsWithTheReason) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  store.register_device({.device_id = "hand-1", .model = "two-link", .first_seen_unix_s = kT0});
  FaultTracker tracker(store);
  (void)tracker.update(store, "hand-1", std::nullopt, kT0, {bad(1), bad(2)});
  ASSERT_EQ(store.faults(open_only()).size(), 2U);

  EXPECT_EQ(record_rebaseline(store, {"hand-1", 2, kT0 + 10, "sensor replaced"}), 1);
  tracker.forget("hand-1", 2);
  const auto events = store.faults({});
  ASSERT_EQ(events.size(), 2U);
  for (const FaultEvent& e : events) {
    if (e.joint == 2) {
      EXPECT_FALSE(e.is_open());
      EXPECT_EQ(e.cleared_unix_s, kT0 + 10);
      EXPECT_EQ(cleared_reason(store, e.id), "rebaseline: sensor replaced");
    } else {
      EXPECT_TRUE(e.is_open());
      EXPECT_EQ(cleared_reason(store, e.id), std::nullopt);
    }
  }
  // The joint's next bad verdict is a new event, not the closed one continued.
  const FaultChanges changes =
      tracker.update(store, "hand-1", std::nullopt, kT0 + 20, {bad(1), bad(2)});
  EXPECT_EQ(changes.opened, 1);
  EXPECT_EQ(store.faults(open_only()).size(), 2U);

  EXPECT_EQ(record_rebaseline(store, {"hand-1", 0, kT0 + 30, "whole arm swapped"}), 2);
  const auto marks = rebaseline_marks(store, "hand-1");
  ASSERT_EQ(marks.size(), 2U);
  EXPECT_EQ(marks[0].joint, 2);
  EXPECT_EQ(marks[0].reason, "sensor replaced");
  EXPECT_EQ(marks[1].joint, 0);
  EXPECT_DOUBLE_EQ(marks[1].time_unix_s, kT0 + 30);
  EXPECT_TRUE(rebaseline_marks(store, "other").empty());
}

TEST(RebaselineMarks, BadMarksAreRefused) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  store.register_device({.device_id = "hand-1", .model = "two-link", .first_seen_unix_s = kT0});
  EXPECT_THROW(record_rebaseline(store, {"nobody", 0, kT0, ""}), std::invalid_argument);
  EXPECT_THROW(record_rebaseline(store, {"hand-1", -1, kT0, ""}), std::invalid_argument);
  EXPECT_THROW(record_rebaseline(store, {"hand-1", 1, NAN, ""}), std::invalid_argument);
  EXPECT_TRUE(rebaseline_marks(store).empty());
  const auto reader = HistoryReader::open_reader(dir.file("h.db"));
  EXPECT_TRUE(rebaseline_marks(reader).empty());
}

}  // namespace
}  // namespace gravitas::daemon::store
