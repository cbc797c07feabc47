// clang-format off
// Measured (generated; do not edit) with:
//   tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp
// Re-measure after any change to the quick check, the estimator, the plant or a device model.
#include "estimator/measured_check_spread.hpp"

namespace gravitas::estimator {
namespace {

// two-link: 200 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kTwoLinkJoints[] = {
    {0.0002065, 0.007844},  // joint 1, 200 checks
    {0.0005513, 0.01655},  // joint 2, 200 checks
};
constexpr MeasuredCheckSpread kTwoLink{"two-link", 2, 200, "tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp", kTwoLinkJoints};

// six-dof: 100 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kSixDofJoints[] = {
    {0, 0},  // joint 1, 0 checks
    {0.000339, 0.0102},  // joint 2, 100 checks
    {0.00016, 0.01663},  // joint 3, 100 checks
    {0.0003211, 0.02033},  // joint 4, 100 checks
    {0.001629, 0.113},  // joint 5, 100 checks
    {0.0005622, 0.02373},  // joint 6, 100 checks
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
