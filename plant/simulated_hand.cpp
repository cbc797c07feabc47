#include "plant/simulated_hand.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "plant/chain_kernel.hpp"
#include "plant/fault_range.hpp"
#include "plant/gaussian_noise.hpp"
#include "plant/integrator_tableau.hpp"
#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// Tension of an elastic tendon that cannot push: zero when slack, never negative.
double tendon_tension(double stiffness, double damping, double stretch, double stretch_rate) {
  return stretch > 0.0 ? std::max(0.0, stiffness * stretch + damping * stretch_rate) : 0.0;
}

/// Round to nearest, halves up, for 0 <= x < 2^52: truncation of x + 1/2 is a conversion the
/// compiler inlines, where std::round is a library call on the baseline instruction set.
double nearest_code(double x) { return static_cast<double>(static_cast<std::int64_t>(x + 0.5)); }

/// The integrated state packed block after block, N entries each (N = joint count), so that
/// the Runge-Kutta updates are flat loops; the derivative has the same layout.
enum Block : std::size_t { kTheta, kThetaDot, kMotorA, kMotorADot, kMotorB, kMotorBDot, kBlocks };
using Packed = std::array<double, kBlocks * kMaxJoints>;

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

/// Per-joint sensor constants derived once from the model (the transmission's and the end stops'
/// are in DriveCoefficients).
struct JointConstants {
  double full_scale_v = 8.0;
  double inverse_full_scale_per_v = 0.0;
  double lsb_v = 0.0;
  double inverse_lsb_per_v = 0.0;
  double adc_codes_max = 0.0;
  double differentiator_omega_rad_per_s = 0.0;
  double differentiator_decay = 0.0;        ///< exp(-omega h) for one substep
  double differentiator_slope_scale = 0.0;  ///< 1 / (omega h): voltage step to slope / omega
  double inverse_differentiator_gain_per_s = 0.0;
  // The sensor law in force (fault levels applied), as q = theta * volts_per_rad - offset_v.
  double volts_per_rad = 0.0;
  double offset_v = 0.0;
};

/// Per-joint coefficients of the transmission, friction and motors in force during one sampling
/// period (fault levels and currents applied), one array per coefficient, built once and
/// refreshed only where a fault or a command changes them.
struct DriveCoefficients {
  using PerJoint = std::array<double, kMaxJoints>;
  PerJoint drive_sign{};  ///< +1 if increasing sensor voltage means increasing theta
  PerJoint drum_m{};
  PerJoint capstan_m{};
  PerJoint pretension_stretch_m{};
  PerJoint stiffness_n_per_m{};
  PerJoint damping_n_s_per_m{};
  PerJoint tendon_a_intact{};  ///< 1, or 0 once tendon A has snapped
  PerJoint half_backlash_rad{};
  PerJoint friction_scale{};
  PerJoint coulomb_n_m{};
  PerJoint coulomb_velocity_scale_rad_per_s{};
  PerJoint viscous_n_m_s_per_rad{};
  PerJoint theta_min_rad{};  ///< mechanical stops
  PerJoint theta_max_rad{};
  PerJoint stop_stiffness_n_m_per_rad{};
  PerJoint stop_damping_n_m_s_per_rad{};
  PerJoint torque_constant_n_m_per_a{};
  PerJoint current_a_amp{};
  PerJoint current_b_amp{};
  PerJoint motor_coulomb_n_m{};
  PerJoint motor_coulomb_velocity_scale_rad_per_s{};
  PerJoint motor_viscous_n_m_s_per_rad{};
  PerJoint inverse_rotor_inertia{};  ///< a product is quicker than the quotient
};

/// Tensions of tendons A and B of joint i, the drum at `drum` and turning at `drum_dot` (towards
/// +q); `base_*` is each tendon's stretch from its pretension and motor angle.
std::pair<double, double> tendon_pair(const DriveCoefficients& c, std::size_t i, double base_a,
                                      double base_b, double phi_a_dot, double phi_b_dot,
                                      double drum, double drum_dot) {
  const double ta =
      c.tendon_a_intact[i] * tendon_tension(c.stiffness_n_per_m[i], c.damping_n_s_per_m[i],
                                            base_a - c.drum_m[i] * drum,
                                            c.capstan_m[i] * phi_a_dot - c.drum_m[i] * drum_dot);
  const double tb =
      tendon_tension(c.stiffness_n_per_m[i], c.damping_n_s_per_m[i], base_b + c.drum_m[i] * drum,
                     c.capstan_m[i] * phi_b_dot + c.drum_m[i] * drum_dot);
  return {ta, tb};
}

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
  ChainData chain_data;  ///< for energy(); the hot path needs no world poses
  ChainKernel kernel;
  std::array<JointConstants, kMaxJoints> constants{};
  DriveCoefficients drive;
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
  GaussianNoise normal;
  int n = 0;
  double substep_s = 0.0;
  bool faults_in_force = false;  ///< fault levels other than none were last set
  bool tensions_stale = false;   ///< state's tensions predate the last period (see state())
  std::array<double, kMaxJoints> trig_reference_theta{};  ///< see advance_fixed()
  JointTrig trig_reference;
  /// One sampling period of substeps, compiled for the joint count (chosen once).
  void (Impl::*advance_period)() = nullptr;

  Impl(DeviceModel m, std::uint64_t seed) : model(std::move(m)), normal(seed) {
    validate(model);
    n = model.description.joint_count();
    substep_s = model.description.period_s / model.substeps;
    build_chain();
    kernel = make_chain_kernel(chain);
    for (int j = 0; j < n; ++j) build_constants(j);
    build_drive();
    advance_period = with_joint_count(n, [&](auto count) {
      constexpr std::size_t kN = decltype(count)::value;
      return model.integrator == Integrator::kClassicRk4
                 ? &Impl::advance_fixed<kN, kClassicRk4>
                 : &Impl::advance_fixed<kN, kLowDissipationRk4>;
    });
  }

  const JointTruth& truth(int j) const { return model.joints[static_cast<std::size_t>(j)]; }
  const JointDescription& desc(int j) const {
    return model.description.joints[static_cast<std::size_t>(j)];
  }
  JointConstants& k(int j) { return constants[static_cast<std::size_t>(j)]; }
  const JointConstants& k(int j) const { return constants[static_cast<std::size_t>(j)]; }
  ActiveFaults& fault(int j) { return active[static_cast<std::size_t>(j)]; }
  /// Joint j's transmission geometry and stops, read out of `drive`.
  struct DriveJoint {
    double drive_sign, drum_m, capstan_m, pretension_stretch_m, theta_min_rad, theta_max_rad;
  };
  DriveJoint drive_joint(int j) const {
    const auto i = static_cast<std::size_t>(j);
    return {drive.drive_sign[i],           drive.drum_m[i],        drive.capstan_m[i],
            drive.pretension_stretch_m[i], drive.theta_min_rad[i], drive.theta_max_rad[i]};
  }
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
    const auto i = static_cast<std::size_t>(j);
    drive.drive_sign[i] = t.sensor.gain_deg_per_v > 0.0 ? 1.0 : -1.0;
    drive.drum_m[i] = d.transmission.joint_drum_radius_m;
    drive.capstan_m[i] = d.transmission.motor_capstan_radius_m;
    drive.pretension_stretch_m[i] = d.transmission.pretension_n / t.tendon.stiffness_n_per_m;
    const double a = (t.sensor.gain_deg_per_v * d.limit_min_v + t.sensor.offset_deg) / kDegPerRad;
    const double b = (t.sensor.gain_deg_per_v * d.limit_max_v + t.sensor.offset_deg) / kDegPerRad;
    drive.theta_min_rad[i] = std::min(a, b);
    drive.theta_max_rad[i] = std::max(a, b);
    c.full_scale_v = std::max(std::abs(d.limit_min_v), std::abs(d.limit_max_v));
    c.inverse_full_scale_per_v = 1.0 / c.full_scale_v;
    const double codes = std::ldexp(1.0, t.sensor.adc_bits);
    c.lsb_v = (d.adc_max_v - d.adc_min_v) / codes;
    c.inverse_lsb_per_v = 1.0 / c.lsb_v;
    c.adc_codes_max = codes - 1.0;
    c.differentiator_omega_rad_per_s =
        2.0 * std::numbers::pi * t.sensor.differentiator_bandwidth_hz;
    c.differentiator_decay = std::exp(-c.differentiator_omega_rad_per_s * substep_s);
    c.differentiator_slope_scale = 1.0 / (c.differentiator_omega_rad_per_s * substep_s);
    c.inverse_differentiator_gain_per_s = 1.0 / d.differentiator_gain_s;
  }

  void reset(const JointVector& theta0) {
    state = PlantState{};
    state.theta_rad = theta0;
    for (int j = 0; j < n; ++j) set_trig_reference(static_cast<std::size_t>(j), theta0(j));
    state.theta_dot_rad_per_s = JointVector::Zero(n);
    state.motor_a_rad.resize(n);
    state.motor_b_rad.resize(n);
    state.motor_a_rad_per_s = JointVector::Zero(n);
    state.motor_b_rad_per_s = JointVector::Zero(n);
    for (int j = 0; j < n; ++j) {
      // Motor zero is where the tendon has its pretension stretch at theta = 0.
      const auto i = static_cast<std::size_t>(j);
      const double x = drive.drive_sign[i] * theta0(j);
      state.motor_a_rad(j) = drive.drum_m[i] * x / drive.capstan_m[i];
      state.motor_b_rad(j) = -drive.drum_m[i] * x / drive.capstan_m[i];
    }
    current_a = JointVector::Zero(n);
    current_b = JointVector::Zero(n);
    refresh_drive();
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
    const JointConstants& c = k(j);
    const double q = theta_rad * c.volts_per_rad - c.offset_v;
    if (f.nonlinearity == 0.0) return q;
    const double u = q * c.inverse_full_scale_per_v;
    return q + f.nonlinearity * c.full_scale_v * u * u * u;
  }

  TransmissionForces transmission(int j, double theta, double theta_dot, double phi_a,
                                  double phi_a_dot, double phi_b, double phi_b_dot) const {
    const auto i = static_cast<std::size_t>(j);
    const DriveCoefficients& c = drive;
    const double stiffness = c.stiffness_n_per_m[i];
    const double damping = c.damping_n_s_per_m[i];
    const double x = c.drive_sign[i] * theta;
    const double x_dot = c.drive_sign[i] * theta_dot;
    const double base_a = c.pretension_stretch_m[i] + c.capstan_m[i] * phi_a;
    const double base_b = c.pretension_stretch_m[i] + c.capstan_m[i] * phi_b;
    const auto tensions = [&](double drum, double drum_dot) {
      return tendon_pair(c, i, base_a, base_b, phi_a_dot, phi_b_dot, drum, drum_dot);
    };
    TransmissionForces out;
    // The drum carries the tendons; a slipped cable lets it move within +/- backlash/2 of the
    // link without transmitting torque. It is massless, so it sits against a stop whenever the
    // tendons pull it there, and otherwise where their tensions balance.
    const double half = c.half_backlash_rad[i];
    const auto [ta_lo, tb_lo] = tensions(x - half, x_dot);
    if (half == 0.0 || ta_lo - tb_lo <= 0.0) {
      out = {ta_lo, tb_lo, c.drum_m[i] * (ta_lo - tb_lo)};
      return out;
    }
    const auto [ta_hi, tb_hi] = tensions(x + half, x_dot);
    if (ta_hi - tb_hi >= 0.0) {
      out = {ta_hi, tb_hi, c.drum_m[i] * (ta_hi - tb_hi)};
      return out;
    }
    // Drum floating inside the free play: equal tensions, nothing reaches the link.
    double common = 0.0;
    if (c.tendon_a_intact[i] != 0.0) {
      const double stretch = 0.5 * (base_a + base_b);
      common = tendon_tension(stiffness, damping, stretch,
                              0.5 * c.capstan_m[i] * (phi_a_dot + phi_b_dot));
    }
    out = {common, common, 0.0};
    return out;
  }

  /// Time derivative of the packed state. The per-joint laws are written one joint at a time
  /// on scalars: as Eigen arrays of two, their selects were stored element by element and read
  /// back as pairs, a store-forwarding stall on every evaluation.
  template <std::size_t N>
  void derivative(const Packed& x, const JointTrig& trig, Packed& dx) const {
    const DriveCoefficients& c = drive;
    // Smooth Coulomb law F v / sqrt(v^2 + v_s^2): odd, bounded by F, Lipschitz (slope F / v_s).
    const auto coulomb = [](double force, double v, double scale) {
      return force * v / std::sqrt(v * v + scale * scale);
    };
    std::array<double, N> tau;
    for (std::size_t i = 0; i < N; ++i) {
      const double theta = x[kTheta * N + i];
      const double theta_dot = x[kThetaDot * N + i];
      const double phi_a_dot = x[kMotorADot * N + i];
      const double phi_b_dot = x[kMotorBDot * N + i];
      const TransmissionForces tf =
          transmission(static_cast<int>(i), theta, theta_dot, x[kMotorA * N + i], phi_a_dot,
                       x[kMotorB * N + i], phi_b_dot);
      // Mechanical end stops push only, and only beyond the limits.
      const double stop_c_v = c.stop_damping_n_m_s_per_rad[i] * theta_dot;
      double stop = 0.0;
      if (theta > c.theta_max_rad[i]) {
        stop = std::min(0.0,
                        -c.stop_stiffness_n_m_per_rad[i] * (theta - c.theta_max_rad[i]) - stop_c_v);
      } else if (theta < c.theta_min_rad[i]) {
        stop = std::max(0.0,
                        -c.stop_stiffness_n_m_per_rad[i] * (theta - c.theta_min_rad[i]) - stop_c_v);
      }
      tau[i] = c.drive_sign[i] * tf.link_torque_x_n_m -
               c.friction_scale[i] *
                   (coulomb(c.coulomb_n_m[i], theta_dot, c.coulomb_velocity_scale_rad_per_s[i]) +
                    c.viscous_n_m_s_per_rad[i] * theta_dot) +
               stop;
      const auto motor_accel = [&](double current, double tension, double w) {
        const double friction =
            coulomb(c.motor_coulomb_n_m[i], w, c.motor_coulomb_velocity_scale_rad_per_s[i]) +
            c.motor_viscous_n_m_s_per_rad[i] * w;
        return (c.torque_constant_n_m_per_a[i] * current - c.capstan_m[i] * tension - friction) *
               c.inverse_rotor_inertia[i];
      };
      dx[kTheta * N + i] = theta_dot;
      dx[kMotorA * N + i] = phi_a_dot;
      dx[kMotorB * N + i] = phi_b_dot;
      dx[kMotorADot * N + i] = motor_accel(c.current_a_amp[i], tf.tension_a_n, phi_a_dot);
      dx[kMotorBDot * N + i] = motor_accel(c.current_b_amp[i], tf.tension_b_n, phi_b_dot);
    }
    chain_forward_dynamics<N>(kernel, trig, locked,
                              std::span<const double, N>(x.data() + kThetaDot * N, N),
                              std::span<const double, N>(tau.data(), N),
                              std::span<double, N>(dx.data() + kThetaDot * N, N));
  }

  /// One substep of an explicit Runge-Kutta method (integrator_tableau.hpp). The joint angles
  /// of every stage stay close to the joint's reference angle (`reference`, kept by
  /// advance_fixed() within 1/32 rad of the period's start; with the period's own motion within
  /// 1/16 rad up to 30 rad/s), so their cosines and sines follow from its by the angle-sum
  /// formulas (trig_near falls back to the library beyond).
  template <std::size_t N, const auto& Tableau>
  void runge_kutta_substep(const std::array<double, N>& reference_theta, const JointTrig& reference,
                           Packed& x) {
    constexpr std::size_t size = kBlocks * N;
    constexpr std::size_t stages = std::remove_cvref_t<decltype(Tableau)>::kStages;
    const double h = substep_s;
    std::array<Packed, stages> k;
    Packed y;
    JointTrig trig;
    for (std::size_t stage = 0; stage < stages; ++stage) {
      const Packed* at = &x;
      if (stage > 0) {
        for (std::size_t i = 0; i < size; ++i) {
          double sum = 0.0;
          for (std::size_t q = 0; q < stage; ++q) sum += Tableau.a[stage][q] * k[q][i];
          y[i] = x[i] + h * sum;
        }
        at = &y;
      }
      trig_near<N>(reference_theta, reference, std::span<const double, N>(at->data(), N), trig);
      derivative<N>(*at, trig, k[stage]);
    }
    for (std::size_t i = 0; i < size; ++i) {
      double sum = 0.0;
      for (std::size_t q = 0; q < stages; ++q) sum += Tableau.b[q] * k[q][i];
      x[i] += h * sum;
    }
  }

  /// The state's integrated vectors in Block order.
  std::array<JointVector*, kBlocks> state_blocks() {
    return {&state.theta_rad,         &state.theta_dot_rad_per_s, &state.motor_a_rad,
            &state.motor_a_rad_per_s, &state.motor_b_rad,         &state.motor_b_rad_per_s};
  }

  /// Compiled for the joint count: with a run-time count each block was a library memcpy.
  template <std::size_t N>
  void pack(Packed& x) {
    const auto blocks = state_blocks();
    for (std::size_t b = 0; b < kBlocks; ++b) {
      for (std::size_t i = 0; i < N; ++i) x[b * N + i] = (*blocks[b])(static_cast<Eigen::Index>(i));
    }
  }

  template <std::size_t N>
  void unpack(const Packed& x) {
    const auto blocks = state_blocks();
    for (std::size_t b = 0; b < kBlocks; ++b) {
      for (std::size_t i = 0; i < N; ++i) (*blocks[b])(static_cast<Eigen::Index>(i)) = x[b * N + i];
    }
  }

  /// All substeps of one sampling period. The tendon tensions in `state` are diagnostic only, so
  /// they are computed when state() is next read, for the state the period ends in.
  template <std::size_t N, const auto& Tableau>
  void advance_fixed() {
    Packed x;  // pack() fills the N-joint part, the only part the substeps touch
    pack<N>(x);
    // A joint keeps its reference angle (and the library's cosine and sine of it) until it
    // starts a period farther than half of trig_near's range from it; every other angle's
    // cosine and sine come from the reference's by the angle-sum formulas. A reference is
    // never derived from another, so no rounding accumulates.
    std::array<double, N> reference_theta;
    for (std::size_t i = 0; i < N; ++i) {
      if (!(std::abs(x[i] - trig_reference_theta[i]) <= 0.5 * kTrigNearRange)) {
        set_trig_reference(i, x[i]);
      }
      reference_theta[i] = trig_reference_theta[i];
    }
    const double h = substep_s;
    for (int step = 0; step < model.substeps; ++step) {
      runge_kutta_substep<N, Tableau>(reference_theta, trig_reference, x);
      for (std::size_t i = 0; i < N; ++i) {
        if (locked[i]) x[kThetaDot * N + i] = 0.0;
      }
      // The differentiator is linear: integrate it exactly, with the sensor voltage taken as
      // linear across the substep.
      for (int j = 0; j < static_cast<int>(N); ++j) {
        const JointConstants& c = k(j);
        const double v1 = analog_voltage(j, x[static_cast<std::size_t>(j)]);
        const double slope_over_w = (v1 - analog_v(j)) * c.differentiator_slope_scale;
        const double e0 = analog_v(j) - differentiator_x(j);
        const double e1 = slope_over_w + (e0 - slope_over_w) * c.differentiator_decay;
        differentiator_x(j) = v1 - e1;
        differentiator_y(j) = c.differentiator_omega_rad_per_s * e1;
        analog_v(j) = v1;
      }
      state.time_s += h;
    }
    unpack<N>(x);
    tensions_stale = true;
  }

  void set_trig_reference(std::size_t i, double theta_rad) {
    trig_reference_theta[i] = theta_rad;
    trig_reference.cos_theta[i] = std::cos(theta_rad);
    trig_reference.sin_theta[i] = std::sin(theta_rad);
  }

  /// Brings the diagnostic tensions up to date before anything changes the laws or the state
  /// they were in force for (a fault, a brake) and before state() is read.
  void refresh_tensions() {
    if (tensions_stale) update_tensions();
  }

  void update_tensions() {
    tensions_stale = false;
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
    if (faults.empty() && !faults_in_force) {
      set_drive_currents();  // nothing else to recompute
      return;
    }
    faults_in_force = !faults.empty();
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
    refresh_drive();
  }

  /// The coefficients in `drive` that no fault or command changes and build_constants() leaves.
  void build_drive() {
    DriveCoefficients& c = drive;
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const JointTruth& t = truth(j);
      c.damping_n_s_per_m[i] = t.tendon.damping_n_s_per_m;
      c.coulomb_n_m[i] = t.friction.coulomb_n_m;
      c.coulomb_velocity_scale_rad_per_s[i] = t.friction.coulomb_velocity_scale_rad_per_s;
      c.viscous_n_m_s_per_rad[i] = t.friction.viscous_n_m_s_per_rad;
      c.stop_stiffness_n_m_per_rad[i] = t.end_stop.stiffness_n_m_per_rad;
      c.stop_damping_n_m_s_per_rad[i] = t.end_stop.damping_n_m_s_per_rad;
      c.motor_coulomb_n_m[i] = t.motor.coulomb_friction_n_m;
      c.motor_coulomb_velocity_scale_rad_per_s[i] = t.motor.coulomb_velocity_scale_rad_per_s;
      c.motor_viscous_n_m_s_per_rad[i] = t.motor.viscous_friction_n_m_s_per_rad;
      c.inverse_rotor_inertia[i] = 1.0 / t.motor.rotor_inertia_kg_m2;
    }
  }

  void set_drive_currents() {
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      drive.current_a_amp[i] = current_a(j);
      drive.current_b_amp[i] = current_b(j);
    }
  }

  /// The coefficients in `drive` that the fault levels and the currents set.
  void refresh_drive() {
    set_drive_currents();
    DriveCoefficients& c = drive;
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const JointTruth& t = truth(j);
      const ActiveFaults& f = fault(j);
      c.stiffness_n_per_m[i] = t.tendon.stiffness_n_per_m * (1.0 - f.stiffness_lost);
      c.tendon_a_intact[i] = f.tendon_a_broken ? 0.0 : 1.0;
      c.half_backlash_rad[i] = 0.5 * f.backlash_rad;
      c.friction_scale[i] = 1.0 + f.friction_relative;
      c.torque_constant_n_m_per_a[i] =
          t.motor.torque_constant_n_m_per_a * (1.0 - f.torque_constant_lost);
      JointConstants& sensor = k(j);
      const double gain = t.sensor.gain_deg_per_v * (1.0 + f.gain_relative);
      sensor.volts_per_rad = kDegPerRad / gain;
      sensor.offset_v = (t.sensor.offset_deg + f.offset_deg) / gain;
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
        nearest_code(std::clamp((volts - d.adc_min_v) * c.inverse_lsb_per_v, 0.0, c.adc_codes_max));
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
      const double pos = analog_v(j) + mult * t.sensor.position_noise_v * normal();
      const double gain_s = desc(j).differentiator_gain_s;
      const double vel_out =
          gain_s * differentiator_y(j) + mult * t.sensor.velocity_noise_v * normal();
      const auto i = static_cast<std::size_t>(j);
      reading.position_v(j) = convert(j, pos, reading.position_status[i]);
      reading.velocity_v_per_s(j) =
          convert(j, vel_out, reading.velocity_status[i]) * k(j).inverse_differentiator_gain_per_s;
    }
  }

  double energy() {
    forward_kinematics(chain, chain_data, state.theta_rad);
    double e = potential_energy_j(chain, chain_data) +
               kinetic_energy_j(chain, chain_data, state.theta_dot_rad_per_s);
    for (int j = 0; j < n; ++j) {
      const JointTruth& t = truth(j);
      const DriveJoint c = drive_joint(j);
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
  (s.*s.advance_period)();
  s.sample();
  return ReturnType::kOk;
}

ReturnType SimulatedHand::lock(int joint) {
  if (joint < 0 || joint >= impl_->n) return ReturnType::kError;
  impl_->refresh_tensions();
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
    const Impl::DriveJoint c = s.drive_joint(j);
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
  if (const auto error = magnitude_error(fault.kind, fault.magnitude); !error.empty()) {
    throw std::invalid_argument("fault " + std::string(to_string(fault.kind)) + ": " + error);
  }
  s.refresh_tensions();
  std::erase_if(s.faults,
                [&](const FaultSpec& f) { return f.kind == fault.kind && f.joint == fault.joint; });
  s.faults.push_back(fault);
  s.update_fault_levels();
}

void SimulatedHand::clear_faults() {
  impl_->refresh_tensions();
  impl_->faults.clear();
  impl_->update_fault_levels();
}

const std::vector<FaultSpec>& SimulatedHand::faults() const { return impl_->faults; }
const DeviceModel& SimulatedHand::model() const { return impl_->model; }
const PlantState& SimulatedHand::state() const {
  impl_->refresh_tensions();
  return impl_->state;
}

double SimulatedHand::true_gain_deg_per_v(int joint) const {
  return impl_->truth(joint).sensor.gain_deg_per_v * (1.0 + impl_->fault(joint).gain_relative);
}

double SimulatedHand::true_offset_deg(int joint) const {
  return impl_->truth(joint).sensor.offset_deg + impl_->fault(joint).offset_deg;
}

double SimulatedHand::total_energy_j() const { return impl_->energy(); }

}  // namespace gravitas::plant
