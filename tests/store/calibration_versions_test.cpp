// Calibration versions on a real SQLite file: a version is recorded with its first hand-over and
// read back with the values the device was given; a rollback is a later hand-over of an older
// version; the version in effect is the latest hand-over the driver did not refuse; numbers only
// grow; a device without history and an unknown version are refused.
#include "daemon/store/calibration_versions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

using calibration::Activation;
using calibration::ApplyStatus;

constexpr std::int64_t kNs = 1'000'000'000;

// A stored cycle of `seed` on hand-1 and the version its result would be.
calibration::Version stored_version(HistoryWriter& store, std::uint64_t seed,
                                    std::uint64_t number) {
  auto record = test::random_cycle_record(seed, 2, 0);
  record.device_id = "hand-1";
  (void)store.insert_cycle(record);
  calibration::Version v;
  v.device_id = "hand-1";
  v.version = number;
  v.model = record.result.device;
  v.cycle = seed;
  v.calibrated_ns = static_cast<std::int64_t>(record.started_unix_s) * kNs;
  v.values = calibration::values_of(record.result);
  return v;
}

calibration::Handover handover(std::uint64_t version, std::int64_t at_s, Activation activation,
                               ApplyStatus applied, std::string reason = {}) {
  return {"hand-1", version, at_s * kNs, activation, applied, std::move(reason)};
}

TEST(CalibrationVersions, TheLatestHandoverTheDriverTookIsInEffect) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  EXPECT_EQ(last_version(store, "hand-1"), 0U);
  EXPECT_FALSE(active_calibration(store, "hand-1"));

  const auto v1 = stored_version(store, 1, 1);
  record_version(store, v1, handover(1, 100, Activation::kCalibration, ApplyStatus::kApplied));
  const auto v2 = stored_version(store, 2, 2);
  record_version(store, v2, handover(2, 200, Activation::kCalibration, ApplyStatus::kApplied));
  EXPECT_EQ(last_version(store, "hand-1"), 2U);
  auto active = active_calibration(store, "hand-1");
  ASSERT_TRUE(active);
  EXPECT_EQ(active->calibration.version, 2U);

  // A refused hand-over changes nothing in effect, but is kept.
  const auto v3 = stored_version(store, 3, 3);
  record_version(store, v3, handover(3, 300, Activation::kCalibration, ApplyStatus::kFailed));
  active = active_calibration(store, "hand-1");
  ASSERT_TRUE(active);
  EXPECT_EQ(active->calibration.version, 2U);

  // A rollback: the version before the active one, handed over again.
  const auto before = calibration_version(store, "hand-1", 0, 2);
  ASSERT_TRUE(before);
  EXPECT_EQ(before->version, 1U);
  record_handover(store, handover(1, 400, Activation::kRollback, ApplyStatus::kApplied, "bad"));
  active = active_calibration(store, "hand-1");
  ASSERT_TRUE(active);
  EXPECT_EQ(active->calibration.version, 1U);
  EXPECT_EQ(active->handover.activation, Activation::kRollback);
  EXPECT_EQ(active->handover.reason, "bad");
  EXPECT_EQ(active->handover.handed_ns, 400 * kNs);
  // The values are those the device was given, intervals and gravity model included.
  ASSERT_EQ(active->calibration.values.joints.size(), v1.values.joints.size());
  for (std::size_t j = 0; j < v1.values.joints.size(); ++j) {
    const auto& want = v1.values.joints[j];
    const auto& got = active->calibration.values.joints[j];
    EXPECT_EQ(got.status, want.status);
    if (std::isfinite(want.gain_deg_per_v)) {
      EXPECT_EQ(got.gain_deg_per_v, want.gain_deg_per_v);
      EXPECT_EQ(got.offset_ci95_deg, want.offset_ci95_deg);
    } else {
      EXPECT_FALSE(std::isfinite(got.gain_deg_per_v));
    }
  }
  EXPECT_EQ(active->calibration.values.gravity_model.size(), v1.values.gravity_model.size());
  EXPECT_EQ(active->calibration.calibrated_ns, v1.calibrated_ns);

  const auto all = calibration_handovers(store, "hand-1");
  ASSERT_EQ(all.size(), 4U);
  EXPECT_EQ(all[2].applied, ApplyStatus::kFailed);
  EXPECT_EQ(all[3].version, 1U);
  EXPECT_EQ(calibration_versions(store, "hand-1").size(), 3U);
}

TEST(CalibrationVersions, NumbersOnlyGrowAndUnknownsAreRefused) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  calibration::Version orphan;
  orphan.device_id = "hand-1";
  orphan.version = 1;
  EXPECT_THROW(record_version(store, orphan,
                              handover(1, 1, Activation::kCalibration, ApplyStatus::kApplied)),
               std::invalid_argument)
      << "a device without history";

  const auto v1 = stored_version(store, 1, 1);
  record_version(store, v1, handover(1, 100, Activation::kCalibration, ApplyStatus::kApplied));
  EXPECT_THROW(
      record_version(store, v1, handover(1, 101, Activation::kCalibration, ApplyStatus::kApplied)),
      std::invalid_argument)
      << "a number given twice";
  auto v0 = v1;
  v0.version = 0;
  EXPECT_THROW(
      record_version(store, v0, handover(0, 102, Activation::kCalibration, ApplyStatus::kApplied)),
      std::invalid_argument);
  EXPECT_THROW(record_version(store, stored_version(store, 2, 2),
                              handover(3, 103, Activation::kCalibration, ApplyStatus::kApplied)),
               std::invalid_argument)
      << "a hand-over of another version";
  EXPECT_THROW(
      record_handover(store, handover(7, 104, Activation::kRollback, ApplyStatus::kApplied)),
      std::invalid_argument);
  EXPECT_FALSE(calibration_version(store, "hand-1", 7));
  EXPECT_FALSE(calibration_version(store, "hand-1", 0, 1)) << "nothing before version 1";
  EXPECT_EQ(last_version(store, "hand-1"), 1U) << "refused writes left nothing behind";
  EXPECT_EQ(calibration_handovers(store).size(), 1U);
}

}  // namespace
}  // namespace gravitas::daemon::store
