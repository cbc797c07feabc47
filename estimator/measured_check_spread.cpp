// clang-format off
// Measured (generated; do not edit) with:
//   tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp
// Re-measure after any change to the quick check, the estimator, the plant or a device model.
#include "estimator/measured_check_spread.hpp"

namespace gravitas::estimator {
namespace {

// two-link: 200 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kTwoLinkJoints[] = {
    {0.0001935, 0.006602},  // joint 1, 200 checks
    {0.0004576, 0.02153},  // joint 2, 200 checks
};
constexpr MeasuredCheckSpread kTwoLink{"two-link", 2, 200, "tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp", kTwoLinkJoints};

// six-dof: 100 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kSixDofJoints[] = {
    {0, 0},  // joint 1, 0 checks
    {0.0003329, 0.008799},  // joint 2, 100 checks
    {0.000174, 0.0163},  // joint 3, 100 checks
    {0.0003552, 0.02104},  // joint 4, 100 checks
    {0.001812, 0.1267},  // joint 5, 100 checks
    {0.000858, 0.03861},  // joint 6, 100 checks
};
constexpr MeasuredCheckSpread kSixDof{"six-dof", 6, 100, "tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp", kSixDofJoints};

}  // namespace

const MeasuredCheckSpread* measured_check_spread(std::string_view device, int joint_count) {
  for (const MeasuredCheckSpread* m : {&kTwoLink, &kSixDof}) {
    if (m->device == device && m->joint_count == joint_count) return m;
  }
  return nullptr;
}

}  // namespace gravitas::estimator
