// The history store's state in the published health: typed (store_state), never only prose.
#include <gtest/gtest.h>

#include "daemon/service/health_assessment.hpp"

namespace gravitas::daemon::service {
namespace {

HealthRecord two_joints() {
  HealthRecord record;
  record.verdict.device_id = "d";
  record.verdict.joints.resize(2);
  record.verdict.joints[0].joint = 1;
  record.verdict.joints[0].message = "healthy";
  record.verdict.joints[1].joint = 2;
  record.verdict.joints[1].level = diagnostics::Level::kStale;
  record.verdict.joints[1].message = "no completed cycle for 3h";
  return record;
}

TEST(StoreStateInHealth, AWorkingStoreLeavesTheVerdictAsItIs) {
  const auto marked = to_samples(two_joints(), StoreStatus{});
  ASSERT_EQ(marked.size(), 2U);
  EXPECT_EQ(marked[0].store_state(), "ok");
  EXPECT_EQ(marked[0].level(), 0);
  EXPECT_EQ(marked[0].message(), "healthy");
  EXPECT_EQ(marked[1].level(), 3);
}

TEST(StoreStateInHealth, AFailingStoreIsAtLeastErrorWithItsStateAndTheVerdictKept) {
  StoreStatus status;
  status.state = StoreState::kFull;
  status.queued = 3;
  const auto marked = to_samples(two_joints(), status);
  EXPECT_EQ(marked[0].store_state(), "full");
  EXPECT_EQ(marked[0].level(), 2);
  EXPECT_EQ(marked[0].message(), "history not stored (store full, 3 cycle(s) waiting): healthy");
  EXPECT_EQ(marked[1].level(), 3) << "STALE stays STALE";
  EXPECT_EQ(marked[1].store_state(), "full");
}

TEST(StoreStateInHealth, EveryStateHasItsWireName) {
  EXPECT_EQ(store_state_name(StoreState::kOk), "ok");
  EXPECT_EQ(store_state_name(StoreState::kFull), "full");
  EXPECT_EQ(store_state_name(StoreState::kIoError), "io_error");
  EXPECT_EQ(store_state_name(StoreState::kBusy), "busy");
  EXPECT_EQ(store_state_name(StoreState::kFailing), "failing");
}

}  // namespace
}  // namespace gravitas::daemon::service
