// clang-format off
// Measured (generated; do not edit) with:
//   tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp
// Re-measure after any change to the quick check, the estimator, the plant or a device model.
#include "estimator/measured_check_spread.hpp"

namespace gravitas::estimator {
namespace {

// two-link: 200 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kTwoLinkJoints[] = {
    {0.0001941, 0.01146},  // joint 1, 200 checks
    {0.0003834, 0.01976},  // joint 2, 200 checks
};
constexpr MeasuredCheckSpread kTwoLink{"two-link", 2, 200, "tests/bench/check_spread_table.py --jobs 2 --units two-link:1-200 --units six-dof:1-100 --output estimator/measured_check_spread.cpp", kTwoLinkJoints};

// six-dof: 100 healthy units; per joint, RMS of the gain drift and of the offset drift (deg); 0: never checked (unobservable).
constexpr CheckSpread kSixDofJoints[] = {
    {0, 0},  // joint 1, 0 checks
    {0.0003054, 0.01554},  // joint 2, 100 checks
    {0.000138, 0.01581},  // joint 3, 100 checks
    {0.000313, 0.02008},  // joint 4, 100 checks
    {0.00171, 0.1039},  // joint 5, 100 checks
    {0.0005624, 0.02414},  // joint 6, 100 checks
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
