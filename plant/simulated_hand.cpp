#include "plant/simulated_hand.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// Smooth Coulomb law F v / sqrt(v^2 + v_s^2): odd, bounded by F, Lipschitz (slope F / v_s).
double smooth_coulomb(double force, double velocity, double velocity_scale) {
  return force * velocity / std::sqrt(velocity * velocity + velocity_scale * velocity_scale);
}

/// Tension of an elastic tendon that cannot push: zero when slack, never negative.
double tendon_tension(double stiffness, double damping, double stretch, double stretch_rate) {
  if (stretch <= 0.0) return 0.0;
  return std::max(0.0, stiffness * stretch + damping * stretch_rate);
}

struct Derivative {
  JointVector theta_dot;
  JointVector theta_ddot;
  JointVector motor_a_dot;
  JointVector motor_a_ddot;
  JointVector motor_b_dot;
  JointVector motor_b_ddot;
};

/// Fault effects in force during one sampling period, per joint.
struct ActiveFaults {
  double gain_relative = 0.0;
  double offset_deg = 0.0;
  double noise_multiple = 1.0;
  bool stuck = false;
  double nonlinearity = 0.0;
  double backlash_rad = 0.0;
  double stiffness_lost = 0.0;
  double friction_relative = 0.0;
  bool tendon_a_broken = false;
  double torque_constant_lost = 0.0;
};

/// Per-joint constants derived once from the model.
struct JointConstants {
  double drive_sign = 1.0;  ///< +1 if increasing sensor voltage means increasing theta
  double drum_m = 0.0;
  double capstan_m = 0.0;
  double pretension_stretch_m = 0.0;
  double theta_min_rad = 0.0;  ///< mechanical stops
  double theta_max_rad = 0.0;
  double full_scale_v = 8.0;
  double lsb_v = 0.0;
  double adc_codes_max = 0.0;
  double differentiator_omega_rad_per_s = 0.0;
  double differentiator_decay = 0.0;  ///< exp(-omega h) for one substep
};

/// Tendon tensions and the torque they put on the link, for one joint.
struct TransmissionForces {
  double tension_a_n = 0.0;
  double tension_b_n = 0.0;
  double link_torque_x_n_m = 0.0;  ///< towards +q
};

}  // namespace

struct SimulatedHand::Impl {
  DeviceModel model;
  ChainModel chain;
  ChainData chain_data;
  std::array<JointConstants, kMaxJoints> constants{};
  std::array<ActiveFaults, kMaxJoints> active{};
  std::array<bool, kMaxJoints> locked{};
  std::array<double, kMaxJoints> stuck_v{};
  std::vector<FaultSpec> faults;
  PlantState state;
  JointVector current_a;
  JointVector current_b;
  JointVector differentiator_x;  ///< low-pass state of the analog differentiator, volts
  JointVector differentiator_y;  ///< its output, sensor volts per second
  JointVector analog_v;          ///< sensor voltage at the end of the last substep
  SensorReading reading;
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  Eigen::LLT<JointMatrix> llt;
  int n = 0;
  double substep_s = 0.0;

  Impl(DeviceModel m, std::uint64_t seed) : model(std::move(m)), rng(seed) {
    validate(model);
    n = model.description.joint_count();
    substep_s = model.description.period_s / model.substeps;
    build_chain();
    for (int j = 0; j < n; ++j) build_constants(j);
  }

  const JointTruth& truth(int j) const { return model.joints[static_cast<std::size_t>(j)]; }
  const JointDescription& desc(int j) const {
    return model.description.joints[static_cast<std::size_t>(j)];
  }
  JointConstants& k(int j) { return constants[static_cast<std::size_t>(j)]; }
  const JointConstants& k(int j) const { return constants[static_cast<std::size_t>(j)]; }
  ActiveFaults& fault(int j) { return active[static_cast<std::size_t>(j)]; }
  const ActiveFaults& fault(int j) const { return active[static_cast<std::size_t>(j)]; }

  void build_chain() {
    chain.joint_count = n;
    chain.gravity_m_per_s2 = model.description.gravity_m_per_s2;
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      chain.origin_m[i] = desc(j).placement.origin_m;
      chain.rotation[i] = desc(j).placement.rotation;
      chain.mass_kg[i] = truth(j).link.mass_kg;
      chain.com_m[i] = truth(j).link.com_m;
      chain.inertia_kg_m2[i] = truth(j).link.inertia_kg_m2;
    }
  }

  void build_constants(int j) {
    const JointTruth& t = truth(j);
    const JointDescription& d = desc(j);
    JointConstants& c = k(j);
    c.drive_sign = t.sensor.gain_deg_per_v > 0.0 ? 1.0 : -1.0;
    c.drum_m = d.transmission.joint_drum_radius_m;
    c.capstan_m = d.transmission.motor_capstan_radius_m;
    c.pretension_stretch_m = d.transmission.pretension_n / t.tendon.stiffness_n_per_m;
    const double a = (t.sensor.gain_deg_per_v * d.limit_min_v + t.sensor.offset_deg) / kDegPerRad;
    const double b = (t.sensor.gain_deg_per_v * d.limit_max_v + t.sensor.offset_deg) / kDegPerRad;
    c.theta_min_rad = std::min(a, b);
    c.theta_max_rad = std::max(a, b);
    c.full_scale_v = std::max(std::abs(d.limit_min_v), std::abs(d.limit_max_v));
    const double codes = std::ldexp(1.0, t.sensor.adc_bits);
    c.lsb_v = (d.adc_max_v - d.adc_min_v) / codes;
    c.adc_codes_max = codes - 1.0;
    c.differentiator_omega_rad_per_s =
        2.0 * std::numbers::pi * t.sensor.differentiator_bandwidth_hz;
    c.differentiator_decay = std::exp(-c.differentiator_omega_rad_per_s * substep_s);
  }

  void reset(const JointVector& theta0) {
    state = PlantState{};
    state.theta_rad = theta0;
    state.theta_dot_rad_per_s = JointVector::Zero(n);
    state.motor_a_rad.resize(n);
    state.motor_b_rad.resize(n);
    state.motor_a_rad_per_s = JointVector::Zero(n);
    state.motor_b_rad_per_s = JointVector::Zero(n);
    for (int j = 0; j < n; ++j) {
      // Motor zero is where the tendon has its pretension stretch at theta = 0.
      const double x = k(j).drive_sign * theta0(j);
      state.motor_a_rad(j) = k(j).drum_m * x / k(j).capstan_m;
      state.motor_b_rad(j) = -k(j).drum_m * x / k(j).capstan_m;
    }
    current_a = JointVector::Zero(n);
    current_b = JointVector::Zero(n);
    analog_v.resize(n);
    for (int j = 0; j < n; ++j) analog_v(j) = analog_voltage(j, state.theta_rad(j));
    differentiator_x = analog_v;
    differentiator_y = JointVector::Zero(n);
    update_tensions();
    sample();
  }

  /// Healthy-or-faulty analog sensor voltage for joint angle theta (before noise and ADC).
  double analog_voltage(int j, double theta_rad) const {
    const ActiveFaults& f = fault(j);
    if (f.stuck) return stuck_v[static_cast<std::size_t>(j)];
    const double gain = truth(j).sensor.gain_deg_per_v * (1.0 + f.gain_relative);
    const double offset = truth(j).sensor.offset_deg + f.offset_deg;
    const double q = (theta_rad * kDegPerRad - offset) / gain;
    const double u = q / k(j).full_scale_v;
    return q + f.nonlinearity * k(j).full_scale_v * u * u * u;
  }

  TransmissionForces transmission(int j, double theta, double theta_dot, double phi_a,
                                  double phi_a_dot, double phi_b, double phi_b_dot) const {
    const JointConstants& c = k(j);
    const ActiveFaults& f = fault(j);
    const double stiffness = truth(j).tendon.stiffness_n_per_m * (1.0 - f.stiffness_lost);
    const double damping = truth(j).tendon.damping_n_s_per_m;
    const double x = c.drive_sign * theta;
    const double x_dot = c.drive_sign * theta_dot;
    const double base_a = c.pretension_stretch_m + c.capstan_m * phi_a;
    const double base_b = c.pretension_stretch_m + c.capstan_m * phi_b;
    const auto tensions = [&](double drum, double drum_dot) {
      const double ta = f.tendon_a_broken
                            ? 0.0
                            : tendon_tension(stiffness, damping, base_a - c.drum_m * drum,
                                             c.capstan_m * phi_a_dot - c.drum_m * drum_dot);
      const double tb = tendon_tension(stiffness, damping, base_b + c.drum_m * drum,
                                       c.capstan_m * phi_b_dot + c.drum_m * drum_dot);
      return std::pair{ta, tb};
    };
    TransmissionForces out;
    // The drum carries the tendons; a slipped cable lets it move within +/- backlash/2 of the
    // link without transmitting torque. It is massless, so it sits against a stop whenever the
    // tendons pull it there, and otherwise where their tensions balance.
    const double half = 0.5 * f.backlash_rad;
    const auto [ta_lo, tb_lo] = tensions(x - half, x_dot);
    if (half == 0.0 || ta_lo - tb_lo <= 0.0) {
      out = {ta_lo, tb_lo, c.drum_m * (ta_lo - tb_lo)};
      return out;
    }
    const auto [ta_hi, tb_hi] = tensions(x + half, x_dot);
    if (ta_hi - tb_hi >= 0.0) {
      out = {ta_hi, tb_hi, c.drum_m * (ta_hi - tb_hi)};
      return out;
    }
    // Drum floating inside the free play: equal tensions, nothing reaches the link.
    double common = 0.0;
    if (!f.tendon_a_broken) {
      const double stretch = 0.5 * (base_a + base_b);
      common =
          tendon_tension(stiffness, damping, stretch, 0.5 * c.capstan_m * (phi_a_dot + phi_b_dot));
    }
    out = {common, common, 0.0};
    return out;
  }

  double end_stop_torque(int j, double theta, double theta_dot) const {
    const EndStopTruth& s = truth(j).end_stop;
    const JointConstants& c = k(j);
    if (theta > c.theta_max_rad) {
      return std::min(0.0, -s.stiffness_n_m_per_rad * (theta - c.theta_max_rad) -
                               s.damping_n_m_s_per_rad * theta_dot);
    }
    if (theta < c.theta_min_rad) {
      return std::max(0.0, -s.stiffness_n_m_per_rad * (theta - c.theta_min_rad) -
                               s.damping_n_m_s_per_rad * theta_dot);
    }
    return 0.0;
  }

  void derivative(const PlantState& s, Derivative& d) {
    d.theta_dot = s.theta_dot_rad_per_s;
    d.motor_a_dot = s.motor_a_rad_per_s;
    d.motor_b_dot = s.motor_b_rad_per_s;
    d.motor_a_ddot.resize(n);
    d.motor_b_ddot.resize(n);
    JointVector tau(n);
    for (int j = 0; j < n; ++j) {
      const TransmissionForces tf =
          transmission(j, s.theta_rad(j), s.theta_dot_rad_per_s(j), s.motor_a_rad(j),
                       s.motor_a_rad_per_s(j), s.motor_b_rad(j), s.motor_b_rad_per_s(j));
      const JointTruth& t = truth(j);
      const ActiveFaults& f = fault(j);
      const double friction_scale = 1.0 + f.friction_relative;
      const double v = s.theta_dot_rad_per_s(j);
      tau(j) = k(j).drive_sign * tf.link_torque_x_n_m -
               friction_scale * (smooth_coulomb(t.friction.coulomb_n_m, v,
                                                t.friction.coulomb_velocity_scale_rad_per_s) +
                                 t.friction.viscous_n_m_s_per_rad * v) +
               end_stop_torque(j, s.theta_rad(j), v);
      const double kt = t.motor.torque_constant_n_m_per_a * (1.0 - f.torque_constant_lost);
      const auto motor_accel = [&](double current, double tension, double w) {
        const double friction = smooth_coulomb(t.motor.coulomb_friction_n_m, w,
                                               t.motor.coulomb_velocity_scale_rad_per_s) +
                                t.motor.viscous_friction_n_m_s_per_rad * w;
        return (kt * current - k(j).capstan_m * tension - friction) / t.motor.rotor_inertia_kg_m2;
      };
      d.motor_a_ddot(j) = motor_accel(current_a(j), tf.tension_a_n, s.motor_a_rad_per_s(j));
      d.motor_b_ddot(j) = motor_accel(current_b(j), tf.tension_b_n, s.motor_b_rad_per_s(j));
    }
    forward_kinematics(chain, chain_data, s.theta_rad);
    JointVector bias(n);
    inverse_dynamics(chain, chain_data, s.theta_dot_rad_per_s, JointVector::Zero(n), 1.0, bias);
    JointMatrix mass;
    mass_matrix(chain, chain_data, mass);
    JointVector rhs = tau - bias;
    for (int j = 0; j < n; ++j) {
      if (!locked[static_cast<std::size_t>(j)]) continue;
      // A braked joint does not move: drop its row and column from the solve.
      mass.row(j).setZero();
      mass.col(j).setZero();
      mass(j, j) = 1.0;
      rhs(j) = 0.0;
    }
    llt.compute(mass);
    d.theta_ddot = llt.solve(rhs);
  }

  static void add_scaled(const PlantState& s, const Derivative& d, double h, PlantState& out) {
    out.theta_rad = s.theta_rad + h * d.theta_dot;
    out.theta_dot_rad_per_s = s.theta_dot_rad_per_s + h * d.theta_ddot;
    out.motor_a_rad = s.motor_a_rad + h * d.motor_a_dot;
    out.motor_a_rad_per_s = s.motor_a_rad_per_s + h * d.motor_a_ddot;
    out.motor_b_rad = s.motor_b_rad + h * d.motor_b_dot;
    out.motor_b_rad_per_s = s.motor_b_rad_per_s + h * d.motor_b_ddot;
  }

  void rk4_substep() {
    const double h = substep_s;
    Derivative k1, k2, k3, k4;
    PlantState tmp;
    derivative(state, k1);
    add_scaled(state, k1, 0.5 * h, tmp);
    derivative(tmp, k2);
    add_scaled(state, k2, 0.5 * h, tmp);
    derivative(tmp, k3);
    add_scaled(state, k3, h, tmp);
    derivative(tmp, k4);
    const double w = h / 6.0;
    state.theta_rad += w * (k1.theta_dot + 2.0 * k2.theta_dot + 2.0 * k3.theta_dot + k4.theta_dot);
    state.theta_dot_rad_per_s +=
        w * (k1.theta_ddot + 2.0 * k2.theta_ddot + 2.0 * k3.theta_ddot + k4.theta_ddot);
    state.motor_a_rad +=
        w * (k1.motor_a_dot + 2.0 * k2.motor_a_dot + 2.0 * k3.motor_a_dot + k4.motor_a_dot);
    state.motor_a_rad_per_s +=
        w * (k1.motor_a_ddot + 2.0 * k2.motor_a_ddot + 2.0 * k3.motor_a_ddot + k4.motor_a_ddot);
    state.motor_b_rad +=
        w * (k1.motor_b_dot + 2.0 * k2.motor_b_dot + 2.0 * k3.motor_b_dot + k4.motor_b_dot);
    state.motor_b_rad_per_s +=
        w * (k1.motor_b_ddot + 2.0 * k2.motor_b_ddot + 2.0 * k3.motor_b_ddot + k4.motor_b_ddot);
    for (int j = 0; j < n; ++j) {
      if (locked[static_cast<std::size_t>(j)]) state.theta_dot_rad_per_s(j) = 0.0;
    }
    // The differentiator is linear: integrate it exactly, with the sensor voltage taken as
    // linear across the substep.
    for (int j = 0; j < n; ++j) {
      const JointConstants& c = k(j);
      const double v1 = analog_voltage(j, state.theta_rad(j));
      const double slope = (v1 - analog_v(j)) / h;
      const double w_c = c.differentiator_omega_rad_per_s;
      const double e0 = analog_v(j) - differentiator_x(j);
      const double e1 = slope / w_c + (e0 - slope / w_c) * c.differentiator_decay;
      differentiator_x(j) = v1 - e1;
      differentiator_y(j) = w_c * e1;
      analog_v(j) = v1;
    }
    state.time_s += h;
    update_tensions();
  }

  void update_tensions() {
    state.tension_a_n.resize(n);
    state.tension_b_n.resize(n);
    for (int j = 0; j < n; ++j) {
      const TransmissionForces tf = transmission(
          j, state.theta_rad(j), state.theta_dot_rad_per_s(j), state.motor_a_rad(j),
          state.motor_a_rad_per_s(j), state.motor_b_rad(j), state.motor_b_rad_per_s(j));
      state.tension_a_n(j) = tf.tension_a_n;
      state.tension_b_n(j) = tf.tension_b_n;
    }
  }

  void update_fault_levels() {
    std::array<bool, kMaxJoints> was_stuck{};
    for (int j = 0; j < n; ++j) {
      was_stuck[static_cast<std::size_t>(j)] = fault(j).stuck;
      fault(j) = ActiveFaults{};
    }
    for (const FaultSpec& f : faults) {
      const double fraction = fault_fraction(f, state.time_s);
      const double level = f.magnitude * fraction;
      ActiveFaults& a = fault(f.joint);
      const auto i = static_cast<std::size_t>(f.joint);
      switch (f.kind) {
        case FaultKind::kSensorGain:
          a.gain_relative = level;
          break;
        case FaultKind::kSensorOffset:
          a.offset_deg = level;
          break;
        case FaultKind::kSensorNoise:
          a.noise_multiple = 1.0 + (f.magnitude - 1.0) * fraction;
          break;
        case FaultKind::kSensorStuck:
          if (fraction > 0.0) {
            // The channel freezes at the voltage it had when the fault struck.
            if (!was_stuck[i]) stuck_v[i] = analog_v(f.joint);
            a.stuck = true;
          }
          break;
        case FaultKind::kSensorNonlinearity:
          a.nonlinearity = level;
          break;
        case FaultKind::kTendonSlack:
          a.backlash_rad = level / kDegPerRad;
          break;
        case FaultKind::kTendonStiffness:
          a.stiffness_lost = level;
          break;
        case FaultKind::kTendonFriction:
          a.friction_relative = level;
          break;
        case FaultKind::kTendonBreak:
          a.tendon_a_broken = fraction > 0.0;
          break;
        case FaultKind::kMotorTorque:
          a.torque_constant_lost = level;
          break;
      }
    }
  }

  /// ADC conversion: clip to the span, quantise to the converter's codes.
  double convert(int j, double volts, ChannelStatus& status) const {
    const JointDescription& d = desc(j);
    const JointConstants& c = k(j);
    if (!std::isfinite(volts)) {
      status = ChannelStatus::kInvalid;
      return std::numeric_limits<double>::quiet_NaN();
    }
    status = (volts < d.adc_min_v || volts > d.adc_max_v) ? ChannelStatus::kSaturated
                                                          : ChannelStatus::kOk;
    const double code =
        std::clamp(std::round((volts - d.adc_min_v) / c.lsb_v), 0.0, c.adc_codes_max);
    if (code >= c.adc_codes_max && volts > d.adc_max_v - c.lsb_v) {
      status = ChannelStatus::kSaturated;
    }
    return d.adc_min_v + code * c.lsb_v;
  }

  void sample() {
    reading.time_s = state.time_s;
    reading.position_v.resize(n);
    reading.velocity_v_per_s.resize(n);
    for (int j = 0; j < n; ++j) {
      const JointTruth& t = truth(j);
      const double mult = fault(j).noise_multiple;
      const double pos = analog_v(j) + mult * t.sensor.position_noise_v * normal(rng);
      const double gain_s = desc(j).differentiator_gain_s;
      const double vel_out =
          gain_s * differentiator_y(j) + mult * t.sensor.velocity_noise_v * normal(rng);
      const auto i = static_cast<std::size_t>(j);
      reading.position_v(j) = convert(j, pos, reading.position_status[i]);
      reading.velocity_v_per_s(j) = convert(j, vel_out, reading.velocity_status[i]) / gain_s;
    }
  }

  double energy() {
    forward_kinematics(chain, chain_data, state.theta_rad);
    double e = potential_energy_j(chain, chain_data) +
               kinetic_energy_j(chain, chain_data, state.theta_dot_rad_per_s);
    for (int j = 0; j < n; ++j) {
      const JointTruth& t = truth(j);
      const JointConstants& c = k(j);
      e += 0.5 * t.motor.rotor_inertia_kg_m2 *
           (state.motor_a_rad_per_s(j) * state.motor_a_rad_per_s(j) +
            state.motor_b_rad_per_s(j) * state.motor_b_rad_per_s(j));
      const double stiffness = t.tendon.stiffness_n_per_m * (1.0 - fault(j).stiffness_lost);
      const double x = c.drive_sign * state.theta_rad(j);
      const double sa = c.pretension_stretch_m + c.capstan_m * state.motor_a_rad(j) - c.drum_m * x;
      const double sb = c.pretension_stretch_m + c.capstan_m * state.motor_b_rad(j) + c.drum_m * x;
      if (sa > 0.0 && !fault(j).tendon_a_broken) e += 0.5 * stiffness * sa * sa;
      if (sb > 0.0) e += 0.5 * stiffness * sb * sb;
      const double th = state.theta_rad(j);
      const double over = th > c.theta_max_rad   ? th - c.theta_max_rad
                          : th < c.theta_min_rad ? th - c.theta_min_rad
                                                 : 0.0;
      e += 0.5 * t.end_stop.stiffness_n_m_per_rad * over * over;
    }
    return e;
  }
};

namespace {

JointVector mid_range_pose(const DeviceModel& model) {
  const int n = model.description.joint_count();
  JointVector theta(n);
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const JointDescription& d = model.description.joints[i];
    const SensorTruth& s = model.joints[i].sensor;
    theta(j) =
        (s.gain_deg_per_v * 0.5 * (d.limit_min_v + d.limit_max_v) + s.offset_deg) / kDegPerRad;
  }
  return theta;
}

}  // namespace

SimulatedHand::SimulatedHand(DeviceModel model, std::uint64_t seed)
    : SimulatedHand(model, seed, (validate(model), mid_range_pose(model))) {}

SimulatedHand::SimulatedHand(DeviceModel model, std::uint64_t seed,
                             const JointVector& initial_theta_rad)
    : impl_(std::make_unique<Impl>(std::move(model), seed)) {
  if (initial_theta_rad.size() != impl_->n || !initial_theta_rad.allFinite()) {
    throw std::invalid_argument(impl_->model.source + ": initial pose must have " +
                                std::to_string(impl_->n) + " finite joint angles");
  }
  impl_->reset(initial_theta_rad);
}

SimulatedHand::~SimulatedHand() = default;
SimulatedHand::SimulatedHand(SimulatedHand&&) noexcept = default;
SimulatedHand& SimulatedHand::operator=(SimulatedHand&&) noexcept = default;

const DeviceDescription& SimulatedHand::description() const { return impl_->model.description; }

ReturnType SimulatedHand::read(SensorReading& reading) {
  reading = impl_->reading;
  return ReturnType::kOk;
}

ReturnType SimulatedHand::write(const MotorCommand& command) {
  Impl& s = *impl_;
  if (command.current_a_amp.size() != s.n || command.current_b_amp.size() != s.n ||
      !command.current_a_amp.allFinite() || !command.current_b_amp.allFinite()) {
    return ReturnType::kError;
  }
  for (int j = 0; j < s.n; ++j) {
    const double limit = s.truth(j).motor.current_limit_a;
    s.current_a(j) = std::clamp(command.current_a_amp(j), -limit, limit);
    s.current_b(j) = std::clamp(command.current_b_amp(j), -limit, limit);
  }
  s.update_fault_levels();
  for (int i = 0; i < s.model.substeps; ++i) s.rk4_substep();
  s.sample();
  return ReturnType::kOk;
}

ReturnType SimulatedHand::lock(int joint) {
  if (joint < 0 || joint >= impl_->n) return ReturnType::kError;
  impl_->locked[static_cast<std::size_t>(joint)] = true;
  impl_->state.theta_dot_rad_per_s(joint) = 0.0;
  return ReturnType::kOk;
}

ReturnType SimulatedHand::unlock(int joint) {
  if (joint < 0 || joint >= impl_->n) return ReturnType::kError;
  impl_->locked[static_cast<std::size_t>(joint)] = false;
  return ReturnType::kOk;
}

bool SimulatedHand::is_locked(int joint) const {
  return joint >= 0 && joint < impl_->n && impl_->locked[static_cast<std::size_t>(joint)];
}

ReturnType SimulatedHand::settle_motors(const MotorCommand& command) {
  Impl& s = *impl_;
  if (command.current_a_amp.size() != s.n || command.current_b_amp.size() != s.n ||
      !command.current_a_amp.allFinite() || !command.current_b_amp.allFinite()) {
    return ReturnType::kError;
  }
  for (int j = 0; j < s.n; ++j) {
    const JointTruth& t = s.truth(j);
    const JointConstants& c = s.k(j);
    const double kt = t.motor.torque_constant_n_m_per_a * (1.0 - s.fault(j).torque_constant_lost);
    const double stiffness = t.tendon.stiffness_n_per_m * (1.0 - s.fault(j).stiffness_lost);
    const double limit = t.motor.current_limit_a;
    const double x = c.drive_sign * s.state.theta_rad(j);
    // At rest, motor torque equals capstan radius times tension; a tendon that would need to
    // push is left just slack.
    const auto stretch = [&](double current) {
      return std::max(0.0, kt * std::clamp(current, -limit, limit) / c.capstan_m) / stiffness;
    };
    s.state.motor_a_rad(j) =
        (stretch(command.current_a_amp(j)) - c.pretension_stretch_m + c.drum_m * x) / c.capstan_m;
    s.state.motor_b_rad(j) =
        (stretch(command.current_b_amp(j)) - c.pretension_stretch_m - c.drum_m * x) / c.capstan_m;
    s.state.motor_a_rad_per_s(j) = 0.0;
    s.state.motor_b_rad_per_s(j) = 0.0;
  }
  s.update_tensions();
  return ReturnType::kOk;
}

void SimulatedHand::inject(const FaultSpec& fault) {
  Impl& s = *impl_;
  if (fault.joint < 0 || fault.joint >= s.n) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) + ": joint " +
                                std::to_string(fault.joint + 1) + " does not exist (device has " +
                                std::to_string(s.n) + " joints)");
  }
  if (!std::isfinite(fault.magnitude) || !std::isfinite(fault.onset_s)) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) +
                                ": magnitude and onset must be finite");
  }
  if (fault.profile == FaultProfile::kRamp && !(fault.ramp_s > 0.0)) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) +
                                ": a ramp needs ramp_s > 0");
  }
  const bool fraction_kind =
      fault.kind == FaultKind::kTendonStiffness || fault.kind == FaultKind::kMotorTorque;
  if (fraction_kind && (fault.magnitude < 0.0 || fault.magnitude >= 1.0)) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) +
                                ": magnitude is the fraction lost and must be in [0, 1)");
  }
  if (fault.kind == FaultKind::kSensorNoise && fault.magnitude < 1.0) {
    throw std::invalid_argument(
        "fault sensor_noise: magnitude is a multiple of the nominal "
        "noise and must be >= 1");
  }
  if ((fault.kind == FaultKind::kTendonSlack || fault.kind == FaultKind::kTendonFriction) &&
      fault.magnitude < 0.0) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) +
                                ": magnitude must be >= 0");
  }
  if (fault.kind == FaultKind::kSensorGain && fault.magnitude <= -1.0) {
    throw std::invalid_argument("fault sensor_gain: relative change must be > -1");
  }
  std::erase_if(s.faults,
                [&](const FaultSpec& f) { return f.kind == fault.kind && f.joint == fault.joint; });
  s.faults.push_back(fault);
  s.update_fault_levels();
}

void SimulatedHand::clear_faults() {
  impl_->faults.clear();
  impl_->update_fault_levels();
}

const std::vector<FaultSpec>& SimulatedHand::faults() const { return impl_->faults; }
const DeviceModel& SimulatedHand::model() const { return impl_->model; }
const PlantState& SimulatedHand::state() const { return impl_->state; }

double SimulatedHand::true_gain_deg_per_v(int joint) const {
  return impl_->truth(joint).sensor.gain_deg_per_v * (1.0 + impl_->fault(joint).gain_relative);
}

double SimulatedHand::true_offset_deg(int joint) const {
  return impl_->truth(joint).sensor.offset_deg + impl_->fault(joint).offset_deg;
}

double SimulatedHand::total_energy_j() const { return impl_->energy(); }

}  // namespace gravitas::plant
