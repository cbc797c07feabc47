// Physical behaviour of the simulated hand: energy, equilibrium, sensors, brakes, tendons,
// determinism and integration accuracy.
#include "plant/simulated_hand.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace gravitas::plant {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

DeviceModel lossless(const char* device) {
  DeviceModel m = load_device(device);
  for (auto& j : m.joints) {
    j.friction.coulomb_n_m = 0.0;
    j.friction.viscous_n_m_s_per_rad = 0.0;
    j.motor.coulomb_friction_n_m = 0.0;
    j.motor.viscous_friction_n_m_s_per_rad = 0.0;
    j.tendon.damping_n_s_per_m = 0.0;
    j.end_stop.damping_n_m_s_per_rad = 0.0;
  }
  return m;
}

MotorCommand zero_command(int n) {
  MotorCommand c;
  c.current_a_amp = JointVector::Zero(n);
  c.current_b_amp = JointVector::Zero(n);
  return c;
}

MotorCommand bias_command(const DeviceDescription& d) {
  MotorCommand c;
  currents_for_torque(d, JointVector::Zero(d.joint_count()), c);
  return c;
}

// Energy: with no friction, damping or input, total energy is conserved. The arm swings 8 degrees
// about its hanging equilibrium while constant bias currents (conservative: potential
// -k_t i phi) hold the tendons' pretension, raised so that no tendon goes slack. End stops are
// removed: their contact is only continuous, which would make this a test of contact events.
JointVector hanging_pose(const ChainModel& chain) {
  JointVector q = JointVector::Zero(chain.joint_count);
  for (int it = 0; it < 40000; ++it) q -= 0.5 * test::gravity_torque(chain, q);  // descend V(q)
  return q;
}

class EnergyConservation : public ::testing::TestWithParam<const char*> {};

TEST_P(EnergyConservation, DriftBelowOnePpmOverTenSeconds) {
  DeviceModel m = lossless(GetParam());
  for (auto& j : m.description.joints) j.transmission.pretension_n = 30.0;
  for (auto& j : m.joints) {
    j.motor.current_limit_a = 1e3;
    j.end_stop.stiffness_n_m_per_rad = 0.0;
  }
  for (auto& j : m.description.joints) j.transmission.current_limit_a = 1e3;
  const int n = m.description.joint_count();
  const ChainModel chain = test::chain_of(m);
  const JointVector hanging = hanging_pose(chain);
  ASSERT_LT(test::gravity_torque(chain, hanging).cwiseAbs().maxCoeff(), 1e-4);
  const MotorCommand command = bias_command(m.description);
  SimulatedHand hand(m, 3, hanging + JointVector::Constant(n, 8.0 * kRadPerDeg));
  ASSERT_EQ(hand.settle_motors(command), ReturnType::kOk);
  const auto energy = [&]() {
    double e = hand.total_energy_j();
    const auto& s = hand.state();
    for (int j = 0; j < n; ++j) {
      const double kt = m.joints[static_cast<std::size_t>(j)].motor.torque_constant_n_m_per_a;
      e -= kt * (command.current_a_amp(j) * s.motor_a_rad(j) +
                 command.current_b_amp(j) * s.motor_b_rad(j));
    }
    return e;
  };
  const double e0 = energy();
  double worst = 0.0;
  double min_tension = 1e9;
  double scale = 0.0;  // the largest link kinetic energy: the energy the swing exchanges
  ChainData d;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(hand.write(command), ReturnType::kOk);
    worst = std::max(worst, std::abs(energy() - e0));
    const auto& s = hand.state();
    forward_kinematics(chain, d, s.theta_rad);
    scale = std::max(scale, kinetic_energy_j(chain, d, s.theta_dot_rad_per_s));
    min_tension = std::min({min_tension, s.tension_a_n.minCoeff(), s.tension_b_n.minCoeff()});
  }
  EXPECT_GT(scale, 1e-3) << "the arm should swing";
  EXPECT_GT(min_tension, 0.0) << "a tendon went slack";
  EXPECT_LT(worst / scale, 1e-6) << "energy drift " << worst << " J over swing energy " << scale
                                 << " J";
}

INSTANTIATE_TEST_SUITE_P(Devices, EnergyConservation, ::testing::Values("two-link", "six-dof"));

TEST(StaticEquilibrium, ExactGravityTorqueThroughTendonsHoldsThePose) {
  DeviceModel m = load_device("two-link");
  test::silence_sensors(m);
  SimulatedHand hand(m, 5);
  const JointVector start = hand.state().theta_rad;
  const JointVector g = test::gravity_torque(test::chain_of(m), start);
  MotorCommand command;
  currents_for_torque(hand.description(), test::to_drive_torque(m, g), command);
  for (int k = 0; k < 3000; ++k) ASSERT_EQ(hand.write(command), ReturnType::kOk);
  const auto& s = hand.state();
  for (int j = 0; j < 2; ++j) {
    // Tendon stretch under the new load lets the link settle within a few hundredths of a degree.
    EXPECT_NEAR(s.theta_rad(j), start(j), 0.1 * kRadPerDeg) << "joint " << j + 1;
    EXPECT_LT(std::abs(s.theta_dot_rad_per_s(j)), 1e-3);
    const double drum =
        m.description.joints[static_cast<std::size_t>(j)].transmission.joint_drum_radius_m;
    const double torque =
        (m.joints[static_cast<std::size_t>(j)].sensor.gain_deg_per_v < 0 ? -1 : 1) * drum *
        (s.tension_a_n(j) - s.tension_b_n(j));
    EXPECT_NEAR(torque, g(j), 1e-3 * std::abs(g(j)) + 1e-4) << "joint " << j + 1;
  }
  // Without the gravity torque the same arm falls away.
  SimulatedHand loose(m, 5);
  const MotorCommand bias = bias_command(loose.description());
  for (int k = 0; k < 500; ++k) loose.write(bias);
  EXPECT_GT(std::abs(loose.state().theta_rad(0) - start(0)), 5.0 * kRadPerDeg);
}

TEST(Adc, QuantisesToTheConverterStep) {
  DeviceModel m = load_device("two-link");
  test::silence_sensors(m);
  SimulatedHand hand(m, 1);
  const double lsb = 20.0 / 65536.0;
  SensorReading r;
  hand.lock(0);
  hand.lock(1);
  const MotorCommand bias = bias_command(hand.description());
  for (int k = 0; k < 5; ++k) hand.write(bias);
  hand.read(r);
  for (int j = 0; j < 2; ++j) {
    const double code = (r.position_v(j) + 10.0) / lsb;
    EXPECT_NEAR(code, std::round(code), 1e-6);
    const double exact = (hand.state().theta_rad(j) / kRadPerDeg - hand.true_offset_deg(j)) /
                         hand.true_gain_deg_per_v(j);
    EXPECT_LE(std::abs(r.position_v(j) - exact), 0.5 * lsb + 1e-12);
    EXPECT_EQ(r.position_status[static_cast<std::size_t>(j)], ChannelStatus::kOk);
  }
}

TEST(Adc, SaturatesAndFlagsOutsideTheSpan) {
  DeviceModel m = load_device("two-link");
  test::silence_sensors(m);
  // Pose beyond the ADC span: 12 V worth of angle past the offset.
  JointVector pose(2);
  pose << (m.joints[0].sensor.offset_deg + m.joints[0].sensor.gain_deg_per_v * 12.0) * kRadPerDeg,
      0.0;
  SimulatedHand hand(m, 1, pose);
  SensorReading r;
  hand.read(r);
  EXPECT_EQ(r.position_status[0], ChannelStatus::kSaturated);
  EXPECT_NEAR(r.position_v(0), 10.0, 1e-3);
  EXPECT_EQ(r.position_status[1], ChannelStatus::kOk);
}

TEST(Differentiator, FirstOrderWithItsBandwidth) {
  // Lock a swinging joint with the brake: the velocity input steps to zero and the differentiator
  // output decays as exp(-2 pi f_c t).
  DeviceModel m = load_device("two-link");
  test::silence_sensors(m);
  SimulatedHand hand(m, 1);
  const MotorCommand bias = bias_command(hand.description());
  SensorReading r;
  for (int k = 0; k < 150; ++k) hand.write(bias);
  hand.read(r);
  const double true_q_dot =
      hand.state().theta_dot_rad_per_s(1) / kRadPerDeg / hand.true_gain_deg_per_v(1);
  ASSERT_GT(std::abs(true_q_dot), 0.3) << "joint 2 should be swinging";
  // While moving smoothly the reading tracks the true derivative (lag ~0.8 ms).
  EXPECT_NEAR(r.velocity_v_per_s(1), true_q_dot, 0.05 * std::abs(true_q_dot));
  hand.lock(1);
  hand.write(bias);
  hand.read(r);
  const double y1 = r.velocity_v_per_s(1);
  hand.write(bias);
  hand.read(r);
  const double y2 = r.velocity_v_per_s(1);
  const double expected_ratio = std::exp(-2.0 * std::numbers::pi * 200.0 * 1e-3);
  ASSERT_GT(std::abs(y1), 0.05 * std::abs(true_q_dot));
  EXPECT_NEAR(y2 / y1, expected_ratio, 0.03);
}

TEST(Brakes, LockedJointHoldsWhileTheOtherMoves) {
  DeviceModel m = load_device("two-link");
  SimulatedHand hand(m, 2);
  ASSERT_EQ(hand.lock(0), ReturnType::kOk);
  EXPECT_TRUE(hand.is_locked(0));
  EXPECT_FALSE(hand.is_locked(1));
  const double held = hand.state().theta_rad(0);
  const double free_start = hand.state().theta_rad(1);
  const MotorCommand bias = bias_command(hand.description());
  for (int k = 0; k < 1000; ++k) hand.write(bias);
  EXPECT_EQ(hand.state().theta_rad(0), held);
  EXPECT_EQ(hand.state().theta_dot_rad_per_s(0), 0.0);
  EXPECT_GT(std::abs(hand.state().theta_rad(1) - free_start), 5.0 * kRadPerDeg);
  ASSERT_EQ(hand.unlock(0), ReturnType::kOk);
  for (int k = 0; k < 300; ++k) hand.write(bias);
  EXPECT_GT(std::abs(hand.state().theta_rad(0) - held), 1.0 * kRadPerDeg);
  EXPECT_EQ(hand.lock(2), ReturnType::kError);
  EXPECT_EQ(hand.lock(-1), ReturnType::kError);
}

TEST(Tendons, NeverPushAndGoSlackWhenUnwound) {
  DeviceModel m = load_device("two-link");
  SimulatedHand hand(m, 4);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> current(-3.0, 3.0);
  MotorCommand c = zero_command(2);
  bool saw_slack = false;
  for (int k = 0; k < 3000; ++k) {
    if (k % 50 == 0) {
      for (int j = 0; j < 2; ++j) {
        c.current_a_amp(j) = current(rng);
        c.current_b_amp(j) = current(rng);
      }
    }
    hand.write(c);
    const auto& s = hand.state();
    for (int j = 0; j < 2; ++j) {
      ASSERT_GE(s.tension_a_n(j), 0.0);
      ASSERT_GE(s.tension_b_n(j), 0.0);
      saw_slack = saw_slack || s.tension_a_n(j) == 0.0 || s.tension_b_n(j) == 0.0;
    }
  }
  EXPECT_TRUE(saw_slack);
  // Unwinding both motors: the tendons go slack and the arm falls as if uncoupled.
  SimulatedHand unwound(m, 4);
  MotorCommand out = zero_command(2);
  out.current_a_amp.setConstant(-1.0);
  out.current_b_amp.setConstant(-1.0);
  for (int k = 0; k < 200; ++k) unwound.write(out);
  EXPECT_EQ(unwound.state().tension_a_n(0), 0.0);
  EXPECT_EQ(unwound.state().tension_b_n(0), 0.0);
}

TEST(Determinism, SameSeedSameTraceDifferentSeedDifferentNoise) {
  const auto trace = [](std::uint64_t seed) {
    SimulatedHand hand(load_device("two-link"), seed);
    std::mt19937_64 rng(99);  // the command stream is the same for every plant seed
    std::uniform_real_distribution<double> torque(-0.3, 0.3);
    MotorCommand c;
    SensorReading r;
    std::vector<double> out;
    JointVector tq(2);
    for (int k = 0; k < 2000; ++k) {
      tq << torque(rng), torque(rng);
      currents_for_torque(hand.description(), tq, c);
      hand.write(c);
      hand.read(r);
      out.push_back(r.position_v(0));
      out.push_back(r.velocity_v_per_s(1));
    }
    return out;
  };
  const auto a = trace(17);
  EXPECT_EQ(a, trace(17));
  EXPECT_NE(a, trace(18));
}

// The default integration against a reference by the other method (classical RK4) at 64 steps
// per sample, on a gravity-compensated tracking run.
class IntegrationAccuracy : public ::testing::TestWithParam<const char*> {};

TEST_P(IntegrationAccuracy, DefaultSubstepsMatchFineReference) {
  const auto run = [&](bool reference) {
    DeviceModel m = load_device(GetParam());
    if (reference) {
      m.integrator = Integrator::kClassicRk4;
      m.substeps = 64;
    }
    SimulatedHand hand(m, 1);
    const ChainModel c = test::chain_of(m);
    const int n = hand.joint_count();
    const JointVector start = hand.state().theta_rad;
    MotorCommand command;
    std::vector<double> out;
    for (int k = 0; k < 3000; ++k) {
      const auto& s = hand.state();
      const JointVector g = test::gravity_torque(c, s.theta_rad);
      JointVector tau(n);
      for (int j = 0; j < n; ++j) {
        // Wrist motions stay small enough that their low-pretension tendons stay taut: slack
        // events are only continuous and cut the integrator's order (see docs/PLANT.md).
        const double amplitude = j >= 3 ? 0.1 : 0.4;
        const double target =
            start(j) + amplitude * std::sin(2.0 * std::numbers::pi * 0.7 * k * 1e-3);
        const double kp = j >= 3 ? 0.2 : 2.0;
        tau(j) = g(j) + kp * (target - s.theta_rad(j)) - 0.025 * kp * s.theta_dot_rad_per_s(j);
      }
      currents_for_torque(hand.description(), test::to_drive_torque(m, tau), command);
      hand.write(command);
      for (int j = 0; j < n; ++j) out.push_back(hand.state().theta_rad(j));
    }
    return out;
  };
  const auto coarse = run(false);
  const auto fine = run(true);
  double worst = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    if (std::abs(coarse[i] - fine[i]) > worst) {
      worst = std::abs(coarse[i] - fine[i]);
      worst_at = i;
    }
  }
  const auto joints = static_cast<std::size_t>(load_device(GetParam()).description.joint_count());
  SCOPED_TRACE("worst at step " + std::to_string(worst_at / joints) + " joint " +
               std::to_string(worst_at % joints + 1));
  // 0.02 degree: inside the sensor's own noise band (1.5 mV rms, 0.011 to 0.014 degree).
  EXPECT_LT(worst, 0.02 * kRadPerDeg) << "worst joint-angle difference " << worst << " rad";
}

INSTANTIATE_TEST_SUITE_P(Devices, IntegrationAccuracy, ::testing::Values("two-link", "six-dof"));

TEST(HardwareInterface, RejectsBadCommands) {
  SimulatedHand hand(load_device("two-link"), 1);
  MotorCommand c = zero_command(3);
  EXPECT_EQ(hand.write(c), ReturnType::kError);
  c = zero_command(2);
  c.current_a_amp(0) = std::numeric_limits<double>::quiet_NaN();
  const double t = hand.state().time_s;
  EXPECT_EQ(hand.write(c), ReturnType::kError);
  EXPECT_EQ(hand.state().time_s, t);
}

}  // namespace
}  // namespace gravitas::plant
