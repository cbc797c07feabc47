// clang-format off
// Measured (generated; do not edit) with:
//   tests/bench/interval_prior_table.py --jobs 2 --prior-dof 16 --units two-link:1001-1500 --units six-dof:1001-1120 --output estimator/measured_interval_prior.cpp
// Re-measure after any change to the estimator, the plant or a device model.
#include "estimator/interval_prior.hpp"

namespace gravitas::estimator {
namespace {

// two-link: 500 manufactured units; per joint, {gain RMS error (fraction), its RMS over the run's standard error}, {offset RMS error (deg), the same}; 0: not converged on any (unobservable).
constexpr JointIntervalPrior kTwoLinkJoints[] = {
    {{0.0001286, 0.9243}, {0.003629, 0.3885}},  // joint 1, 500 gains, 500 offsets
    {{6.102e-05, 0.671}, {0.008399, 0.9006}},  // joint 2, 500 gains, 500 offsets
};
constexpr MeasuredIntervalPrior kTwoLink{"two-link", 2, 500, 16, "tests/bench/interval_prior_table.py --jobs 2 --prior-dof 16 --units two-link:1001-1500 --units six-dof:1001-1120 --output estimator/measured_interval_prior.cpp", kTwoLinkJoints};

// six-dof: 120 manufactured units; per joint, {gain RMS error (fraction), its RMS over the run's standard error}, {offset RMS error (deg), the same}; 0: not converged on any (unobservable).
constexpr JointIntervalPrior kSixDofJoints[] = {
    {{0, 1}, {0, 1}},  // joint 1, 0 gains, 0 offsets
    {{0.0001528, 0.7855}, {0.007721, 0.7165}},  // joint 2, 120 gains, 120 offsets
    {{9.502e-05, 1.069}, {0.0191, 1.751}},  // joint 3, 120 gains, 120 offsets
    {{6.968e-05, 0.7188}, {0.02433, 4.776}},  // joint 4, 120 gains, 120 offsets
    {{0.0002994, 0.5344}, {0.09288, 4.319}},  // joint 5, 120 gains, 120 offsets
    {{0.0001834, 0.7833}, {0.01313, 2.086}},  // joint 6, 120 gains, 120 offsets
};
constexpr MeasuredIntervalPrior kSixDof{"six-dof", 6, 120, 16, "tests/bench/interval_prior_table.py --jobs 2 --prior-dof 16 --units two-link:1001-1500 --units six-dof:1001-1120 --output estimator/measured_interval_prior.cpp", kSixDofJoints};

}  // namespace

const MeasuredIntervalPrior* measured_interval_prior(std::string_view device, int joint_count) {
  for (const MeasuredIntervalPrior* m : {&kTwoLink, &kSixDof}) {
    if (m->device == device && m->joint_count == joint_count) return m;
  }
  return nullptr;
}

}  // namespace gravitas::estimator
