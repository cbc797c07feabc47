#pragma once
// The quick check's own spread, measured offline per device model and shipped with it: the root
// mean square over healthy units of each joint's drift from its reference sweep (each unit
// calibrated, its reference sweep taken, then checked on a fresh plant of the unit, as gravitasd
// does). It is a property of the model, its noise and the check's excitation, not of one unit, so
// it is measured like the diagnostics' spreads (`quick_check_sweep` over many units;
// tests/bench/check_spread_table.py writes measured_check_spread.cpp with the command in its
// header). The check's thresholds are at least a multiple of it (QuickCheckOptions::
// spread_factor): on a joint whose gravity signal is weak (six-dof's wrist pitch, 0.011 N m)
// a 3 s sweep cannot resolve what the fixed floors ask for.

#include <span>
#include <string_view>

namespace gravitas::estimator {

/// Root mean square of one joint's drifts over healthy units (their spread about zero, where
/// the thresholds are, any mean included); 0: not measured.
struct CheckSpread {
  double gain_drift = 0.0;        ///< of JointCheck::gain_drift (a fraction)
  double offset_drift_deg = 0.0;  ///< of JointCheck::offset_drift_deg, degrees
};

struct MeasuredCheckSpread {
  std::string_view device;  ///< device model name (DeviceDescription::name)
  int joint_count;
  int units;                            ///< healthy units it was measured over
  std::string_view command;             ///< the command that measured it
  std::span<const CheckSpread> joints;  ///< per joint (index joint - 1)
};

/// The measured spread of `device` with `joint_count` joints, or nullptr when none was measured
/// (a device of another name: the thresholds' fixed floors alone apply).
[[nodiscard]] const MeasuredCheckSpread* measured_check_spread(std::string_view device,
                                                               int joint_count);

}  // namespace gravitas::estimator
