// Each fault hook changes exactly what it claims, physically.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/fault.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace gravitas::plant {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

FaultSpec step(FaultKind kind, int joint, double magnitude, double onset_s = 0.0) {
  FaultSpec f;
  f.kind = kind;
  f.joint = joint;
  f.magnitude = magnitude;
  f.onset_s = onset_s;
  return f;
}

/// All joints braked 20 degrees off mid-range (where the sensor reads 0 V whatever its gain).
JointVector off_centre_pose(const DeviceModel& m) {
  JointVector pose(m.description.joint_count());
  for (int j = 0; j < pose.size(); ++j) {
    pose(j) = (m.joints[static_cast<std::size_t>(j)].sensor.offset_deg + 20.0) * kRadPerDeg;
  }
  return pose;
}

struct LockedRig {
  explicit LockedRig(DeviceModel m) : model(std::move(m)), hand(model, 8, off_centre_pose(model)) {
    for (int j = 0; j < hand.joint_count(); ++j) hand.lock(j);
  }
  void run(const JointVector& drive_torque, int steps) {
    MotorCommand c;
    currents_for_torque(hand.description(), drive_torque, c);
    for (int k = 0; k < steps; ++k) hand.write(c);
  }
  SensorReading reading() {
    SensorReading r;
    hand.read(r);
    return r;
  }
  DeviceModel model;
  SimulatedHand hand;
};

DeviceModel quiet_two_link() {
  DeviceModel m = load_device("two-link");
  test::silence_sensors(m);
  return m;
}

TEST(SensorFaults, GainAndOffsetChangeOnlyTheReading) {
  for (const FaultKind kind : {FaultKind::kSensorGain, FaultKind::kSensorOffset}) {
    LockedRig rig(quiet_two_link());
    const JointVector zero = JointVector::Zero(2);
    rig.run(zero, 10);
    const double before = rig.reading().position_v(1);
    const double theta_deg = rig.hand.state().theta_rad(1) / kRadPerDeg;
    const double magnitude = kind == FaultKind::kSensorGain ? 0.02 : 0.5;
    rig.hand.inject(step(kind, 1, magnitude, rig.hand.state().time_s));
    rig.run(zero, 10);
    const double alpha = -9.052, beta = 26.299;
    const double expected = kind == FaultKind::kSensorGain ? (theta_deg - beta) / (alpha * 1.02)
                                                           : (theta_deg - beta - 0.5) / alpha;
    EXPECT_NEAR(rig.reading().position_v(1), expected, 2e-4) << to_string(kind);
    EXPECT_NE(rig.reading().position_v(1), before);
    EXPECT_EQ(rig.hand.state().theta_rad(1) / kRadPerDeg, theta_deg);
    EXPECT_DOUBLE_EQ(rig.hand.true_gain_deg_per_v(1),
                     kind == FaultKind::kSensorGain ? alpha * 1.02 : alpha);
    EXPECT_DOUBLE_EQ(rig.hand.true_offset_deg(1),
                     kind == FaultKind::kSensorOffset ? beta + 0.5 : beta);
  }
}

TEST(SensorFaults, NoiseScalesTheReadingSpread) {
  const auto spread = [](double multiple) {
    LockedRig rig(load_device("two-link"));
    if (multiple > 1.0) rig.hand.inject(step(FaultKind::kSensorNoise, 0, multiple));
    const JointVector zero = JointVector::Zero(2);
    double sum = 0.0, sum2 = 0.0;
    const int n = 4000;
    for (int k = 0; k < n; ++k) {
      rig.run(zero, 1);
      const double v = rig.reading().position_v(0);
      sum += v;
      sum2 += v * v;
    }
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  const double ratio = spread(3.0) / spread(1.0);
  EXPECT_NEAR(ratio, 3.0, 0.3);
}

TEST(SensorFaults, StuckChannelFreezesWhileTheJointMoves) {
  DeviceModel m = quiet_two_link();
  SimulatedHand hand(m, 3);
  hand.inject(step(FaultKind::kSensorStuck, 1, 0.0, 0.1));
  MotorCommand bias;
  currents_for_torque(hand.description(), JointVector::Zero(2), bias);
  SensorReading r;
  for (int k = 0; k < 120; ++k) hand.write(bias);
  hand.read(r);
  const double frozen = r.position_v(1);
  const double theta = hand.state().theta_rad(1);
  for (int k = 0; k < 300; ++k) hand.write(bias);
  hand.read(r);
  EXPECT_EQ(r.position_v(1), frozen);
  EXPECT_NEAR(r.velocity_v_per_s(1), 0.0, 1e-9);
  EXPECT_GT(std::abs(hand.state().theta_rad(1) - theta), 2.0 * kRadPerDeg);
}

TEST(SensorFaults, NonlinearityAddsTheCubicTerm) {
  LockedRig rig(quiet_two_link());
  rig.hand.inject(step(FaultKind::kSensorNonlinearity, 0, 0.01));
  rig.run(JointVector::Zero(2), 5);
  const double theta_deg = rig.hand.state().theta_rad(0) / kRadPerDeg;
  const double q = (theta_deg + 17.544) / -7.638;
  const double expected = q + 0.01 * 7.5 * std::pow(q / 7.5, 3);
  EXPECT_NEAR(rig.reading().position_v(0), expected, 2e-4);
}

// With the link braked, reversing the drive torque moves the drum from one side of the free play
// to the other: motor A travels the backlash (times the pulley ratio) further than when healthy.
double motor_travel_on_reversal(double backlash_deg, double stiffness_lost) {
  LockedRig rig(quiet_two_link());
  if (backlash_deg > 0.0) rig.hand.inject(step(FaultKind::kTendonSlack, 1, backlash_deg));
  if (stiffness_lost > 0.0) rig.hand.inject(step(FaultKind::kTendonStiffness, 1, stiffness_lost));
  JointVector tau = JointVector::Zero(2);
  tau(1) = 0.1;
  rig.run(tau, 1500);
  const double a_plus = rig.hand.state().motor_a_rad(1);
  tau(1) = -0.1;
  rig.run(tau, 1500);
  return a_plus - rig.hand.state().motor_a_rad(1);
}

TEST(TendonFaults, SlackAddsBacklashOfTheGivenWidth) {
  const double healthy = motor_travel_on_reversal(0.0, 0.0);
  const double slack = motor_travel_on_reversal(1.0, 0.0);
  const double ratio = 0.03 / 0.004;  // drum over capstan, joint 2
  EXPECT_NEAR((slack - healthy) / ratio, 1.0 * kRadPerDeg, 0.03 * kRadPerDeg);
}

TEST(TendonFaults, StiffnessLossScalesTheElasticTravel) {
  const double healthy = motor_travel_on_reversal(0.0, 0.0);
  const double soft = motor_travel_on_reversal(0.0, 0.5);
  EXPECT_NEAR(soft / healthy, 2.0, 0.05);
}

TEST(MotorFaults, TorqueConstantLossScalesTheTension) {
  const auto tension = [](double lost) {
    LockedRig rig(quiet_two_link());
    if (lost > 0.0) rig.hand.inject(step(FaultKind::kMotorTorque, 0, lost));
    JointVector tau = JointVector::Zero(2);
    tau(0) = 0.2;
    rig.run(tau, 1500);
    return rig.hand.state().tension_a_n(0);
  };
  EXPECT_NEAR(tension(0.2) / tension(0.0), 0.8, 0.005);
}

TEST(TendonFaults, BreakLeavesTendonAWithoutTension) {
  DeviceModel m = load_device("two-link");
  SimulatedHand hand(m, 1);
  hand.inject(step(FaultKind::kTendonBreak, 0, 0.0, 0.05));
  MotorCommand c;
  JointVector tau = JointVector::Constant(2, 0.3);
  currents_for_torque(hand.description(), tau, c);
  for (int k = 0; k < 1000; ++k) {
    hand.write(c);
    if (hand.state().time_s > 0.0515) {  // first full period after onset
      ASSERT_EQ(hand.state().tension_a_n(0), 0.0);
    }
  }
  EXPECT_GT(hand.state().tension_a_n(1), 0.0);
}

// Friction growth: drive the six-dof base yaw (vertical axis: no gravity) to a steady speed and
// compare the torque the tendons deliver with the joint friction law scaled by (1 + magnitude).
// Motor friction is removed and the joint's viscous friction raised so that the steady speed is
// reached within the joint's range.
TEST(TendonFaults, FrictionIncreaseScalesTheJointFriction) {
  for (const double increase : {0.0, 0.3}) {
    DeviceModel m = load_device("six-dof");
    test::silence_sensors(m);
    m.joints[0].motor.coulomb_friction_n_m = 0.0;
    m.joints[0].motor.viscous_friction_n_m_s_per_rad = 0.0;
    m.joints[0].friction.viscous_n_m_s_per_rad = 0.05;
    SimulatedHand hand(m, 2);
    for (int j = 1; j < 6; ++j) hand.lock(j);
    if (increase > 0.0) hand.inject(step(FaultKind::kTendonFriction, 0, increase));
    JointVector tau = JointVector::Zero(6);
    tau(0) = 0.02;
    MotorCommand c;
    currents_for_torque(hand.description(), tau, c);
    for (int k = 0; k < 4000; ++k) hand.write(c);
    const auto& s = hand.state();
    const double v = s.theta_dot_rad_per_s(0);
    ASSERT_GT(std::abs(v), 0.02);
    const JointFrictionTruth& f = m.joints[0].friction;
    const double vs = f.coulomb_velocity_scale_rad_per_s;
    const double law = (1.0 + increase) * (f.coulomb_n_m * v / std::sqrt(v * v + vs * vs) +
                                           f.viscous_n_m_s_per_rad * v);
    const double drum = m.description.joints[0].transmission.joint_drum_radius_m;
    const double sign = m.joints[0].sensor.gain_deg_per_v < 0 ? -1.0 : 1.0;
    const double delivered = sign * drum * (s.tension_a_n(0) - s.tension_b_n(0));
    EXPECT_NEAR(delivered, law, 0.01 * std::abs(law)) << "increase " << increase;
  }
}

TEST(Faults, RampReachesTheMagnitudeAtItsEnd) {
  FaultSpec f = step(FaultKind::kSensorOffset, 0, 2.0, 1.0);
  f.profile = FaultProfile::kRamp;
  f.ramp_s = 4.0;
  EXPECT_EQ(fault_level(f, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(fault_level(f, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(fault_level(f, 5.0), 2.0);
  EXPECT_DOUBLE_EQ(fault_level(f, 50.0), 2.0);
}

TEST(Faults, NamesRoundTripAndBadFaultsAreRefused) {
  for (const char* name :
       {"sensor_gain", "sensor_offset", "sensor_noise", "sensor_stuck", "sensor_nonlinearity",
        "tendon_slack", "tendon_stiffness", "tendon_friction", "tendon_break", "motor_torque"}) {
    const auto kind = fault_kind_from_string(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_EQ(to_string(*kind), name);
  }
  EXPECT_FALSE(fault_kind_from_string("sensor_gian").has_value());
  SimulatedHand hand(load_device("two-link"), 1);
  EXPECT_THROW(hand.inject(step(FaultKind::kSensorGain, 2, 0.01)), std::invalid_argument);
  EXPECT_THROW(hand.inject(step(FaultKind::kMotorTorque, 0, 1.5)), std::invalid_argument);
  EXPECT_THROW(hand.inject(step(FaultKind::kSensorNoise, 0, 0.5)), std::invalid_argument);
  FaultSpec ramp = step(FaultKind::kSensorOffset, 0, 1.0);
  ramp.profile = FaultProfile::kRamp;
  EXPECT_THROW(hand.inject(ramp), std::invalid_argument);
  EXPECT_TRUE(hand.faults().empty());
}

}  // namespace
}  // namespace gravitas::plant
