// The history store's state in the published health: typed (store_state), never only prose.
#include <gtest/gtest.h>

#include "daemon/service/health_assessment.hpp"

namespace gravitas::daemon::service {
namespace {

std::vector<gravitas::msg::JointHealth> two_joints() {
  std::vector<gravitas::msg::JointHealth> health(2);
  health[0].joint(1);
  health[0].level(0);
  health[0].message("converged");
  health[1].joint(2);
  health[1].level(3);
  health[1].message("no completed cycle for 3h");
  return health;
}

TEST(StoreStateInHealth, AWorkingStoreLeavesTheVerdictAsItIs) {
  const auto marked = mark_store(two_joints(), StoreStatus{});
  ASSERT_EQ(marked.size(), 2U);
  EXPECT_EQ(marked[0].store_state(), "ok");
  EXPECT_EQ(marked[0].level(), 0);
  EXPECT_EQ(marked[0].message(), "converged");
  EXPECT_EQ(marked[1].level(), 3);
}

TEST(StoreStateInHealth, AFailingStoreIsAtLeastErrorWithItsStateAndTheVerdictKept) {
  StoreStatus status;
  status.state = StoreState::kFull;
  status.queued = 3;
  const auto marked = mark_store(two_joints(), status);
  EXPECT_EQ(marked[0].store_state(), "full");
  EXPECT_EQ(marked[0].level(), 2);
  EXPECT_EQ(marked[0].message(), "history not stored (store full, 3 cycle(s) waiting): converged");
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
