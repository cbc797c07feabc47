// The simulator's trajectory against one recorded with the straightforward implementation it
// replaced (world-frame forward kinematics, RNEA, link-Jacobian mass matrix, Eigen LLT and one
// std::sin / std::cos per joint and evaluation; commit eccb47e): 20 s of both devices under a
// varying command, with a brake engaged and released, tendon slack and a tendon break. The
// optimised code only reorders floating-point arithmetic, so the angles agree to rounding as
// amplified by the dynamics (about 1e-13 rad on two-link, 1e-11 rad on six-dof; perturbing the
// old code's initial pose by 1e-15 rad moves its own trace by as much). Regenerate kGolden only
// for a deliberate change of the physics.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"

namespace gravitas::plant {
namespace {

constexpr int kSteps = 20000;
constexpr int kCheckpointEvery = 2000;

/// Joint angles every kCheckpointEvery steps (after the step), joint after joint.
std::vector<double> run_scenario(const DeviceModel& model) {
  SimulatedHand hand(model, 7);
  const int n = hand.joint_count();
  hand.inject({FaultKind::kTendonSlack, 0, 1.0, FaultProfile::kStep, 2.0, 0.0});
  hand.inject({FaultKind::kTendonBreak, n - 1, 0.0, FaultProfile::kStep, 12.0, 0.0});
  MotorCommand command;
  JointVector torque(n);
  std::vector<double> out;
  for (int step = 0; step < kSteps; ++step) {
    if (step == 3000) hand.lock(n - 1);
    if (step == 9000) hand.unlock(n - 1);
    if (step == 12000) hand.lock(0);
    if (step == 15000) hand.unlock(0);
    const double t = step * 1e-3;
    for (int j = 0; j < n; ++j) {
      const double wave = std::sin(2.0 * std::numbers::pi * (0.4 + 0.23 * j) * t + j);
      const double square = std::sin(2.0 * std::numbers::pi * 0.15 * t) > 0.0 ? 1.0 : -1.0;
      torque(j) = max_joint_torque_n_m(hand.description(), j) * (0.25 * wave + 0.1 * square);
    }
    currents_for_torque(hand.description(), torque, command);
    hand.write(command);
    if ((step + 1) % kCheckpointEvery == 0) {
      for (int j = 0; j < n; ++j) out.push_back(hand.state().theta_rad(j));
    }
  }
  return out;
}

/// The integration the reference was recorded with: classical RK4 at the substeps of the time
/// (the default is now the low-dissipation method at fewer steps, docs/PLANT.md).
DeviceModel as_recorded(const char* device, int substeps) {
  DeviceModel m = load_device(device);
  m.integrator = Integrator::kClassicRk4;
  m.substeps = substeps;
  return m;
}

/// six-dof as it was when the reference was recorded: the drums and pretensions were enlarged
/// since (docs/PLANT.md) so that the drives hold the arm against gravity.
DeviceModel six_dof_as_recorded() {
  DeviceModel m = as_recorded("six-dof", 8);
  auto& joints = m.description.joints;
  joints[1].transmission.joint_drum_radius_m = 0.045;
  joints[1].transmission.pretension_n = 4.0;
  joints[2].transmission.joint_drum_radius_m = 0.03;
  joints[2].transmission.pretension_n = 3.0;
  joints[3].transmission.joint_drum_radius_m = 0.012;
  return m;
}

void expect_trace(const DeviceModel& model, const std::vector<double>& golden) {
  const std::vector<double> trace = run_scenario(model);
  ASSERT_EQ(trace.size(), golden.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    worst = std::max(worst, std::abs(trace[i] - golden[i]));
  }
  EXPECT_LT(worst, 1e-9) << model.description.name << ": worst joint-angle difference " << worst
                         << " rad";
}

TEST(TraceRegression, TwoLinkMatchesTheReferenceImplementation) {
  expect_trace(
      as_recorded("two-link", 3),
      {
          -1.2066282755284565,  -0.73207972716590641, -1.285408611179121,   -0.20581044956628083,
          -1.3137223809382956,  -0.20581044956628083, -1.3226964907588921,  -0.20581044956628083,
          -1.321677648850917,   -0.73025533160878042, -0.92861143687419956, 1.1055684430494761,
          -0.92861143687419956, 0.72322664181305618,  -1.3269371585834306,  -0.67912793007979877,
          -1.3200847699645419,  0.13646570834938929,  -1.1413984124822474,  1.6493999598509084,
      });
}

TEST(TraceRegression, SixDofMatchesTheReferenceImplementation) {
  expect_trace(
      six_dof_as_recorded(),
      {
          1.1240370023142703,   -1.2685046594023541,  -0.030713137111887286, 0.36058254676993412,
          0.31939799630234605,  -0.75345689417528727, -0.39991953410813641,  -1.2545510416179448,
          0.14292291678242117,  -1.3539472568533912,  1.2962602464583897,    1.0671256744669213,
          -1.0080031140619838,  -0.99071964582646577, -0.48471568802276443,  -1.334211163691214,
          1.333226809344719,    1.0671256744669213,   -1.0259847990563642,   -1.2374452971744738,
          0.015080091462902533, 1.2037723582997391,   0.13646106488361739,   1.0671256744669213,
          1.1008008906073827,   -1.2672645874583468,  0.033356346403044551,  1.163041459301136,
          1.3312290087738843,   0.94358963512847849,  1.1316207349927039,    -1.2457954186935507,
          0.11867590476190494,  -1.2928670778391926,  1.3259614632498127,    0.44398362116340678,
          1.1316207349927039,   -1.1617037661016349,  -0.63797805014830133,  0.53409722294113582,
          1.2537322441967353,   -0.89909505343463592, -1.0172279286661849,   -1.2750787275202138,
          -0.39752632320119025, 0.91037114280801201,  1.3332334855887256,    -1.1002759832037858,
          1.0459716531527117,   -1.262616327576302,   0.96207879391222784,   -1.3257716135543349,
          1.1794232647215113,   -1.1232741765399288,  1.1220446403617355,    -1.0652444546630282,
          -0.14498491754899465, -1.2434190562761651,  1.3336809094643096,    -1.1176751307702837,
      });
}

}  // namespace
}  // namespace gravitas::plant
