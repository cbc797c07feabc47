#include "estimator/calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "estimator/gravity_polynomial.hpp"
#include "estimator/lag_filter.hpp"
#include "estimator/least_squares.hpp"
#include "estimator/triangle_excitation.hpp"
#include "plant/transmission_map.hpp"

namespace gravitas::estimator {

namespace {

// The in-plane angles of a planar two-link chain (axes along the base z, gravity in the plane),
// which the paper's expanded offset model needs; throws otherwise.
PlanarAngles planar_two_link_angles(const plant::DeviceDescription& d, const ChainModel& chain) {
  const std::string why =
      "method 'paper' runs the paper's two-link offset phase, which needs a planar two-link "
      "chain (both axes along the base z axis, gravity perpendicular to them, link 1's centre of "
      "mass on the line to joint 2); device '" +
      d.name + "' is not one: use method 'default'";
  if (d.joint_count() != 2 || chain.terms != 2) throw std::invalid_argument(why);
  PlanarAngles pa;
  for (int j = 0; j < 2; ++j) {
    const auto& jd = d.joints[static_cast<std::size_t>(j)];
    const Eigen::Matrix3d& r = jd.placement.rotation;
    if (std::abs(r(2, 2) - 1.0) > 1e-9) throw std::invalid_argument(why);
    pa.rho[j] = std::atan2(r(1, 0), r(0, 0));
    pa.com[j] = std::atan2(jd.com_direction.y(), jd.com_direction.x());
    if (std::abs(jd.com_direction.z()) > 1e-9 * jd.com_direction.norm()) {
      throw std::invalid_argument(why);
    }
  }
  if (std::abs(d.gravity_m_per_s2.z()) > 1e-9 * d.gravity_m_per_s2.norm()) {
    throw std::invalid_argument(why);
  }
  pa.gravity = std::atan2(d.gravity_m_per_s2.y(), d.gravity_m_per_s2.x());
  return pa;
}

}  // namespace

std::string_view to_string(Method method) { return method == Method::kPaper ? "paper" : "default"; }

std::optional<Method> method_from_string(std::string_view name) {
  if (name == "paper") return Method::kPaper;
  if (name == "default") return Method::kDefault;
  return std::nullopt;
}

CalibrationOptions options_for(Method method) {
  CalibrationOptions o;
  o.method = method;
  if (method == Method::kPaper) {
    o.polynomial_degree = 2;
    o.refine = false;
    o.gain_phase_attempts = 1;  // the paper ran each gain phase once
    o.gain_warmup_runs = 0;
    o.antagonism_current_a = 0.0;
    o.reversal_load_ratio = 0.0;
  }
  return o;
}

CalibrationModel make_calibration_model(const plant::DeviceDescription& description,
                                        const CalibrationOptions& options) {
  const CalibrationOptions& o = options;
  if (o.polynomial_degree < 2 || o.polynomial_degree > kMaxPolynomialDegree ||
      o.polynomial_degree + 3 > kMaxParameters) {
    throw std::invalid_argument("calibration: polynomial_degree must be between 2 and " +
                                std::to_string(kMaxPolynomialDegree));
  }
  if (!(o.range_fraction > 0.1 && o.range_fraction < 1.0)) {
    throw std::invalid_argument("calibration: range_fraction must lie in (0.1, 1)");
  }
  if (!(o.gain_phase_s > o.soft_start_s + 2.0 * o.gain_period_s) ||
      !(o.offset_phase_s > o.offset_soft_start_s + o.offset_period_s) || !(o.move_s > 0.0) ||
      !(o.stiffness_fraction > 0.0) || !(o.sliding_bandwidth_rad_per_s > 0.0) ||
      !(o.block_s > 0.0) || !(o.trace_rate_hz > 0.0) || !(o.tracking_weight_per_damping > 0.0)) {
    throw std::invalid_argument(
        "calibration: phase durations must cover the soft start and two periods; gains, block "
        "length, trace rate and tracking_weight_per_damping must be positive");
  }
  if (!(o.antagonism_current_a >= 0.0) || !(o.antagonism_max_fraction > 0.0)) {
    throw std::invalid_argument(
        "calibration: antagonism_current_a must be >= 0 and antagonism_max_fraction > 0");
  }
  if (!(o.reversal_load_ratio >= 0.0) || !(o.reversal_min_fraction >= 0.0) ||
      !(o.reversal_max_fraction >= o.reversal_min_fraction) || !(o.reversal_max_fraction <= 1.0) ||
      !(o.reversal_frequency_hz > 0.0) ||
      !(o.reversal_frequency_hz * 2.0 * description.period_s < 0.1) || o.reversal_periods < 4 ||
      !(o.reversal_margin_scaled >= 0.0)) {
    throw std::invalid_argument(
        "calibration: reversal probe: load ratio >= 0, 0 <= min fraction <= max fraction <= 1, "
        "a frequency below a twentieth of the sampling rate, at least 4 periods, margin >= 0");
  }
  if (!std::isfinite(o.gain_fit_from_s) ||
      !(o.gain_fit_from_s + o.gain_period_s <= o.gain_phase_s)) {
    throw std::invalid_argument(
        "calibration: gain_fit_from_s must leave at least one gain period of the gain phase to "
        "fit");
  }
  if (o.friction_periods < 1 || o.friction_periods > 10 || !(o.friction_slow_period_s > 0.0) ||
      !(o.friction_fast_period_s > 0.0) || !(o.friction_soft_start_s >= 0.0)) {
    throw std::invalid_argument(
        "calibration: friction_periods must be between 1 and 10, its periods positive and its "
        "soft start >= 0");
  }
  if (o.gain_warmup_runs < 0 || o.gain_warmup_runs > 3) {
    throw std::invalid_argument("calibration: gain_warmup_runs must be between 0 and 3");
  }
  if (o.gain_phase_attempts < 1 || o.gain_phase_attempts > 5) {
    throw std::invalid_argument("calibration: gain_phase_attempts must be between 1 and 5");
  }
  if (!(o.stuck_samples >= 10.0) || !(o.stuck_band_v > 0.0)) {
    throw std::invalid_argument(
        "calibration: stuck_samples must be at least 10 and stuck_band_v positive");
  }
  o.law.validate(o.polynomial_degree + 3);
  (void)LagFilterModel::make(o.regressor_filter_omega_rad_per_s, o.regressor_filter_stages,
                             description.period_s);
  CalibrationModel m;
  m.description = description;
  m.options = options;
  m.options.law.dt_s = description.period_s;
  m.chain = make_chain_model(description);
  for (int j = 0; j < description.joint_count(); ++j) {
    const auto& jd = description.joints[static_cast<std::size_t>(j)];
    m.scaling.push_back(scaling_for_joint(jd));
    const double tmax = plant::max_joint_torque_n_m(description, j);
    if (!(tmax > 0.0) || !std::isfinite(tmax)) {
      throw std::invalid_argument("joint '" + jd.name +
                                  "': the transmission datasheet gives no usable torque");
    }
    m.max_torque_n_m.push_back(tmax);
    m.unobservable_reason.push_back(structural_unobservability(m.chain, j));
  }
  if (o.method == Method::kPaper) m.planar = planar_two_link_angles(description, m.chain);
  return m;
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct JointStats {
  long samples = 0;
  long bad = 0;
  long current_saturated = 0;
  double max_current_fraction = 0.0;
  long same_run = 0;
  double run_anchor_v = kNan;
  double run_reference = 0.0;  ///< scaled reference when the current in-band run began
  bool stuck = false;
  double error_time_s = 0.0;
  bool diverged = false;
  FailureCause abort_cause = FailureCause::kNone;
  std::string abort_reason;
};

// Sensor reading, command and per-joint statistics: the plumbing every phase shares.
class Io {
 public:
  Io(const CalibrationModel& m, plant::HardwareInterface& hw, const std::stop_token& stop)
      : m_(m), hw_(hw), stop_(stop) {
    const int n = m.description.joint_count();
    reading_.position_v = plant::JointVector::Zero(n);
    reading_.velocity_v_per_s = plant::JointVector::Zero(n);
    command_.current_a_amp = plant::JointVector::Zero(n);
    command_.current_b_amp = plant::JointVector::Zero(n);
    torque_ = plant::JointVector::Zero(n);
    q_ = plant::JointVector::Zero(n);
    qd_ = plant::JointVector::Zero(n);
    valid_.fill(false);
    stats_.resize(static_cast<std::size_t>(n));
  }

  void read(bool moving_mask[plant::kMaxJoints]) {
    const bool ok = hw_.read(reading_) == plant::ReturnType::kOk;
    const int n = m_.description.joint_count();
    for (int j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const double q = reading_.position_v(j);
      const double qd = reading_.velocity_v_per_s(j);
      const bool v =
          ok && reading_.position_status[u] == plant::ChannelStatus::kOk && std::isfinite(q);
      const bool vd =
          ok && reading_.velocity_status[u] == plant::ChannelStatus::kOk && std::isfinite(qd);
      valid_[u] = v && vd;
      if (v) q_(j) = q;
      if (vd) qd_(j) = qd;
      if (moving_mask[u]) {
        JointStats& s = stats_[u];
        ++s.samples;
        if (!valid_[u]) ++s.bad;
        if (v && std::abs(q - s.run_anchor_v) <= m_.options.stuck_band_v) {
          ++s.same_run;
        } else if (v) {
          s.run_anchor_v = q;
          s.same_run = 0;
        }
      }
    }
  }

  // Clips and sends the torques of the moving joints (zero for the others); returns false if
  // the hardware refused the command or a stop was requested (then nothing is sent, so every
  // phase loop ends at the sample the stop is seen).
  bool write(bool moving_mask[plant::kMaxJoints]) {
    if (stopped_ || stop_.stop_requested()) {
      stopped_ = true;
      return false;
    }
    const int n = m_.description.joint_count();
    for (int j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (!moving_mask[u]) {
        torque_(j) = 0.0;
        continue;
      }
      const double limit = 0.95 * m_.max_torque_n_m[u];
      const double t = std::isfinite(torque_(j)) ? torque_(j) : 0.0;
      if (std::abs(t) > limit) ++stats_[u].current_saturated;
      torque_(j) = std::clamp(t, -limit, limit);
    }
    plant::currents_for_torque(m_.description, torque_, command_);
    for (int j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (!moving_mask[u]) continue;
      const auto& tr = m_.description.joints[u].transmission;
      const double lim = tr.current_limit_a;
      // Co-contraction: lift both currents together so the unloaded tendon keeps its nominal
      // pretension; a slack tendon would make the transmission switch sides (lost motion).
      if (m_.options.keep_tendons_taut && tr.torque_constant_n_m_per_a > 0.0) {
        const double floor_a =
            tr.pretension_n * tr.motor_capstan_radius_m / tr.torque_constant_n_m_per_a;
        const double low = std::min(command_.current_a_amp(j), command_.current_b_amp(j));
        const double high = std::max(command_.current_a_amp(j), command_.current_b_amp(j));
        const double lift = std::clamp(floor_a - low, 0.0, std::max(0.0, lim - high));
        command_.current_a_amp(j) += lift;
        command_.current_b_amp(j) += lift;
      }
      const double extra = extra_cocontraction_a_[u];
      if (extra > 0.0) {
        command_.current_a_amp(j) = std::min(lim, command_.current_a_amp(j) + extra);
        command_.current_b_amp(j) = std::min(lim, command_.current_b_amp(j) + extra);
      }
      if (lim > 0.0) {
        stats_[u].max_current_fraction =
            std::max({stats_[u].max_current_fraction, command_.current_a_amp(j) / lim,
                      command_.current_b_amp(j) / lim});
      }
    }
    return hw_.write(command_) == plant::ReturnType::kOk;
  }

  /// Current added to both motors of joint j on top of the torque's currents: no net torque
  /// while both tendons pull (the antagonism test).
  void set_cocontraction(int j, double amps) {
    extra_cocontraction_a_[static_cast<std::size_t>(j)] = amps;
  }

  [[nodiscard]] double scaled(int j) const {
    return m_.scaling[static_cast<std::size_t>(j)].to_scaled(q_(j));
  }
  [[nodiscard]] double scaled_rate(int j) const {
    return qd_(j) / m_.scaling[static_cast<std::size_t>(j)].half_range_v;
  }
  [[nodiscard]] double volts(int j) const { return q_(j); }
  [[nodiscard]] bool valid(int j) const { return valid_[static_cast<std::size_t>(j)]; }
  plant::JointVector& torque() { return torque_; }
  [[nodiscard]] const plant::JointVector& position() const { return q_; }
  JointStats& stats(int j) { return stats_[static_cast<std::size_t>(j)]; }
  plant::HardwareInterface& hw() { return hw_; }
  /// A stop request has been seen: no command has been written since.
  [[nodiscard]] bool stopped() const { return stopped_; }
  double sim_time_s = 0.0;

 private:
  const CalibrationModel& m_;
  plant::HardwareInterface& hw_;
  std::stop_token stop_;
  bool stopped_ = false;
  plant::SensorReading reading_;
  plant::MotorCommand command_;
  plant::JointVector torque_;
  plant::JointVector q_;
  plant::JointVector qd_;
  std::array<bool, plant::kMaxJoints> valid_{};
  std::vector<JointStats> stats_;
  std::array<double, plant::kMaxJoints> extra_cocontraction_a_{};
};

void prepare_segment(RecordedSegment& seg, int joints, const std::vector<int>& moving,
                     std::size_t capacity) {
  seg.moving = moving;
  seg.position_v.resize(static_cast<std::size_t>(joints));
  for (auto& v : seg.position_v) {
    v.clear();
    v.reserve(capacity);
  }
  seg.torque_n_m.resize(moving.size());
  for (auto& v : seg.torque_n_m) {
    v.clear();
    v.reserve(capacity);
  }
  seg.valid.clear();
  seg.valid.reserve(capacity);
  seg.first = 0;
}

// Safety and fault checks shared by every moving phase; returns false to abort the phase.
bool check_joint(const CalibrationModel& m, Io& io, int j, double error, double ref_velocity,
                 double dt) {
  JointStats& s = io.stats(j);
  // Where the reference was when the reading entered its band: a stiction hold during a slow
  // soft start also keeps the reading in its band, but the reference has hardly moved then.
  const double reference = io.scaled(j) - error;
  if (s.same_run <= 1) s.run_reference = reference;
  if (std::abs(ref_velocity) > 0.05 && s.same_run >= static_cast<long>(m.options.stuck_samples) &&
      std::abs(reference - s.run_reference) >= m.options.stuck_travel_scaled) {
    s.stuck = true;
    const double at = io.scaled(j);
    char text[256];
    s.abort_cause = std::abs(at) >= m.options.end_stop_scaled ? FailureCause::kEndStop
                                                              : FailureCause::kSensorStuck;
    if (std::abs(at) >= m.options.end_stop_scaled) {
      // A joint pinned on its end stop reads its limit; a dead channel reads wherever it died.
      std::snprintf(text, sizeof text,
                    "the joint stayed at its %s end stop (%.3f V) for %ld samples while commanded "
                    "to move away: a tendon does not pull or the motor does not drive",
                    at > 0.0 ? "upper" : "lower", io.volts(j), s.same_run);
    } else {
      std::snprintf(text, sizeof text,
                    "the position sensor is stuck: its reading stayed within %.3f V of %.3f V for "
                    "%ld samples while the joint was commanded to move",
                    m.options.stuck_band_v, io.volts(j), s.same_run);
    }
    s.abort_reason = text;
    return false;
  }
  if (std::abs(error) > m.options.max_tracking_error) {
    s.error_time_s += dt;
  } else {
    s.error_time_s = 0.0;
  }
  if (s.error_time_s > m.options.divergence_s) {
    s.diverged = true;
    s.abort_cause = FailureCause::kTrackingDiverged;
    s.abort_reason = "the tracking error exceeded " + std::to_string(m.options.max_tracking_error) +
                     " of the half range for " + std::to_string(m.options.divergence_s) + " s";
    return false;
  }
  return true;
}

struct MaskGuard {
  bool mask[plant::kMaxJoints] = {false, false, false, false, false, false};
};

// PD (plus optional feed-forward) tracking of per-joint references; used for friction
// identification, moves and the default offset phase.
template <typename Reference, typename FeedForward>
bool run_pd(const CalibrationModel& m, Io& io, const std::vector<int>& moving, double duration_s,
            Reference&& reference, FeedForward&& feed_forward, RecordedSegment* record) {
  const double dt = m.description.period_s;
  const auto steps = static_cast<long>(std::llround(duration_s / dt));
  MaskGuard g;
  for (int j : moving) g.mask[j] = true;
  std::array<double, plant::kMaxJoints> previous_torque{};
  bool first = true;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    io.read(g.mask);
    bool all_valid = true;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const int j = moving[i];
      const auto u = static_cast<std::size_t>(j);
      const ReferenceSample r = reference(i, t);
      const double kp = m.options.stiffness_fraction * m.max_torque_n_m[u];
      const double kd = kp / m.options.sliding_bandwidth_rad_per_s;
      const double e = io.scaled(j) - r.position;
      const double ed = io.scaled_rate(j) - r.velocity;
      io.torque()(j) = -kp * e - kd * ed + feed_forward(i, t, r);
      all_valid = all_valid && io.valid(j);
      if (!check_joint(m, io, j, e, r.velocity, dt)) return false;
    }
    if (!io.write(g.mask)) return false;
    if (record != nullptr) {
      for (int j = 0; j < m.description.joint_count(); ++j) {
        record->position_v[static_cast<std::size_t>(j)].push_back(io.volts(j));
      }
      for (std::size_t i = 0; i < moving.size(); ++i) {
        const auto u = static_cast<std::size_t>(moving[i]);
        const double tq = io.torque()(moving[i]);
        record->torque_n_m[i].push_back(first ? tq : 0.5 * (tq + previous_torque[u]));
        previous_torque[u] = tq;
      }
      record->valid.push_back(all_valid ? 1 : 0);
    }
    first = false;
    io.sim_time_s += dt;
  }
  return true;
}

JointSeries series_of(const RecordedSegment& seg, const CalibrationModel& m, std::size_t index,
                      double block_s) {
  JointSeries s;
  s.dt_s = m.description.period_s;
  const int j = seg.moving[index];
  const auto& q = seg.position_v[static_cast<std::size_t>(j)];
  s.s.resize(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    s.s[i] = m.scaling[static_cast<std::size_t>(j)].to_scaled(q[i]);
  }
  s.torque_n_m = seg.torque_n_m[index];
  s.valid = seg.valid;
  s.first = seg.first;
  s.block_s = block_s;
  return s;
}

// The gain phase: composite adaptive control of one joint on the gravity polynomial.
struct GainPhaseOutcome {
  bool completed = false;
  Eigen::VectorXd final_estimate;  // period-averaged
  double converged_at_s = kNan;    // online detection
  double settled_after_s = kNan;   // retrospective band on the trace
  double visited_min = 0.0, visited_max = 0.0;
  double prediction_rms_n_m = kNan;
};

GainPhaseOutcome run_gain_phase(const CalibrationModel& m, CalibrationData& data, Io& io, int j,
                                double coulomb_n_m, CalibrationResult& result) {
  const CalibrationOptions& o = m.options;
  const int d = o.polynomial_degree;
  const int p = d + 3;
  const double dt = m.description.period_s;
  const auto u = static_cast<std::size_t>(j);
  const double kp = o.stiffness_fraction * m.max_torque_n_m[u];
  const double lambda = o.sliding_bandwidth_rad_per_s;
  const double kd = kp / lambda;
  const double eps = o.coulomb_velocity_scale;
  TriangleExcitation ex;
  ex.low = -o.range_fraction;
  ex.high = o.range_fraction;
  ex.period_s = o.gain_period_s;
  ex.corner_blend_s = o.corner_blend_s;
  ex.soft_start_s = o.soft_start_s;
  ex.start = io.scaled(j);
  validate(ex);

  CompositeAdaptiveModel law_model = o.law;
  law_model.tracking_weight = std::min(o.law.tracking_weight, o.tracking_weight_per_damping * kd);
  CompositeAdaptiveData law;
  initialise(law_model, law, p);
  const LagFilterModel fm =
      LagFilterModel::make(o.regressor_filter_omega_rad_per_s, o.regressor_filter_stages, dt);
  LagFilterData fd;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFilterChannels, 1> inputs(d + 2);
  RegressorMatrix y(1, p), w(1, p);
  RowVector sigma(1), tau_f(1);

  const auto steps = static_cast<long>(std::llround(o.gain_phase_s / dt));
  const auto period_steps = static_cast<long>(std::llround(o.gain_period_s / dt));
  const auto soft_steps = static_cast<long>(std::llround(o.soft_start_s / dt));
  RecordedSegment& seg = data.sweeps[u];
  prepare_segment(seg, m.description.joint_count(), {j}, static_cast<std::size_t>(steps + 1));
  seg.first =
      static_cast<std::size_t>(std::llround(std::max(o.soft_start_s, o.gain_fit_from_s) / dt));
  const auto trace_every =
      std::max(1L, static_cast<long>(std::llround(1.0 / (o.trace_rate_hz * dt))));
  const std::size_t trace_base = data.trace_time.size();

  MaskGuard g;
  g.mask[j] = true;
  ParameterVector period_sum = ParameterVector::Zero(p);
  ParameterVector previous_mean = ParameterVector::Zero(p);
  ParameterVector last_mean = ParameterVector::Zero(p);
  bool have_previous = false;
  int settled_periods = 0;
  double prediction_sq_sum = 0.0;
  long prediction_count = 0;
  double prev_tau = 0.0;
  GainPhaseOutcome out;
  out.visited_min = std::numeric_limits<double>::infinity();
  out.visited_max = -std::numeric_limits<double>::infinity();
  const double phase_start = io.sim_time_s;
  long k = 0;
  for (; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    io.read(g.mask);
    const double s = io.scaled(j);
    const double sd = io.scaled_rate(j);
    const ReferenceSample r = evaluate(ex, t);
    const double e = s - r.position;
    const double ed = sd - r.velocity;
    sigma(0) = ed + lambda * e;
    const double sdr = r.velocity - lambda * e;
    const double sddr = r.acceleration - lambda * ed;
    y(0, 0) = sddr;
    y(0, 1) = sdr;
    double power = 1.0;
    for (int i = 0; i <= d; ++i) {
      y(0, 2 + i) = power;
      power *= s;
    }
    double tau = 0.0;
    for (int i = 0; i < p; ++i) tau += y(0, i) * law.estimate(i);
    tau += -kd * sigma(0) + coulomb_n_m * std::tanh(sdr / eps);
    io.torque()(j) = tau;
    if (!check_joint(m, io, j, e, r.velocity, dt)) break;
    if (!io.write(g.mask)) break;
    const double applied = io.torque()(j);
    const double aligned = k == 0 ? applied : 0.5 * (applied + prev_tau);
    prev_tau = applied;

    // Filtered regressor and torque (Coulomb feed-forward removed from what the law sees).
    inputs(0) = s;
    power = s;
    for (int i = 1; i <= d; ++i) {
      inputs(i) = power;
      power *= s;
    }
    inputs(d + 1) = aligned - coulomb_n_m * std::tanh(sd / eps);
    step(fm, fd, inputs);
    w(0, 0) = output_acceleration(fm, fd, 0, s);
    w(0, 1) = output_rate(fm, fd, 0, s);
    w(0, 2) = 1.0;
    for (int i = 1; i <= d; ++i) w(0, 2 + i) = output(fm, fd, i);
    tau_f(0) = output(fm, fd, d + 1);
    if (io.valid(j) && k > 50) {
      if (!update(law_model, law, y, sigma, w, tau_f) || law.estimate.norm() > 1e6) {
        io.stats(j).diverged = true;
        io.stats(j).abort_cause = FailureCause::kEstimateDiverged;
        io.stats(j).abort_reason = "the adaptive estimates grew without bound";
        break;
      }
      if (k >= soft_steps) {
        prediction_sq_sum += law.prediction_error_sq;
        ++prediction_count;
      }
    }
    for (int jj = 0; jj < m.description.joint_count(); ++jj) {
      seg.position_v[static_cast<std::size_t>(jj)].push_back(io.volts(jj));
    }
    seg.torque_n_m[0].push_back(aligned);
    seg.valid.push_back(io.valid(j) ? 1 : 0);
    if (k >= soft_steps) {
      out.visited_min = std::min(out.visited_min, s);
      out.visited_max = std::max(out.visited_max, s);
    }
    if (k % trace_every == 0 && data.trace_time.size() < data.trace_time.capacity()) {
      data.trace_time.push_back(io.sim_time_s - phase_start);
      auto& row = data.trace_values[data.trace_time.size() - 1];
      row.assign(law.estimate.data(), law.estimate.data() + p);
    }
    // Online convergence: period means of the gravity function on a grid.
    period_sum += law.estimate;
    if (k >= soft_steps && (k - soft_steps + 1) % period_steps == 0) {
      last_mean = period_sum / static_cast<double>(period_steps);
      if (have_previous) {
        double change = 0.0, scale = 0.0;
        for (int gi = 0; gi <= 8; ++gi) {
          const double sg = -o.range_fraction + 2.0 * o.range_fraction * gi / 8.0;
          double now = 0.0, before = 0.0, pw = 1.0;
          for (int i = 0; i <= d; ++i) {
            now += last_mean(2 + i) * pw;
            before += previous_mean(2 + i) * pw;
            pw *= sg;
          }
          change = std::max(change, std::abs(now - before));
          scale = std::max(scale, std::abs(now));
        }
        if (scale > 0.0 && change <= o.convergence_tolerance * scale) {
          ++settled_periods;
          if (settled_periods >= o.convergence_periods && std::isnan(out.converged_at_s)) {
            out.converged_at_s = t - o.gain_period_s * o.convergence_periods;
          }
        } else {
          settled_periods = 0;
          out.converged_at_s = kNan;
        }
      }
      previous_mean = last_mean;
      have_previous = true;
      period_sum.setZero();
    } else if (k < soft_steps) {
      period_sum.setZero();
    }
    io.sim_time_s += dt;
  }
  out.completed = k == steps;
  out.final_estimate = Eigen::VectorXd(last_mean.head(p));
  if (!have_previous) out.final_estimate = Eigen::VectorXd(law.estimate.head(p));
  if (prediction_count > 0) {
    out.prediction_rms_n_m = std::sqrt(prediction_sq_sum / static_cast<double>(prediction_count));
  }
  // Retrospective settling time of the polynomial coefficients (the paper's Figure 1 reading).
  double band = 0.0;
  for (int i = 2; i < p; ++i) band = std::max(band, std::abs(out.final_estimate(i)));
  band *= o.settle_band;
  double settled = kNan;
  for (std::size_t ti = data.trace_time.size(); ti-- > trace_base;) {
    bool inside = true;
    for (int i = 2; i < p; ++i) {
      if (std::abs(data.trace_values[ti][static_cast<std::size_t>(i)] - out.final_estimate(i)) >
          band) {
        inside = false;
      }
    }
    if (!inside) break;
    settled = data.trace_time[ti];
  }
  out.settled_after_s = settled;
  for (std::size_t ti = trace_base; ti < data.trace_time.size(); ++ti) {
    TracePoint tp;
    tp.time_s = data.trace_time[ti];
    tp.joint = j + 1;
    tp.phase = "gain";
    tp.parameters = data.trace_values[ti];
    result.trace.push_back(std::move(tp));
  }
  data.trace_time.resize(trace_base);
  return out;
}

// Quintic move of joint j to `target` (scaled) under PD with the gravity feed-forward `poly` (a
// zero polynomial: none). False when a safety check aborted it. The joint's statistics are the
// caller's to keep or restore.
bool move_to(const CalibrationModel& m, Io& io, int j, double target, const Eigen::VectorXd& poly) {
  const double from = io.scaled(j);
  const double duration_s = m.options.move_s;
  return run_pd(
      m, io, {j}, duration_s,
      [&](std::size_t, double t) { return quintic_move(from, target, duration_s, t); },
      [&](std::size_t, double, const ReferenceSample& r) {
        return evaluate_polynomial(poly, r.position);
      },
      nullptr);
}

// Antagonism test, with the joint held at mid-range (scaled 0) under PD with the gravity
// feed-forward `poly`: the same extra current on both motors of a healthy pull-pull drive raises
// both tendon tensions alike and leaves the net torque, and so the joint, where it was. A tendon
// that cannot pull (broken) lets the other one's extra tension act alone; the PD holds against it
// with a steady error, kp * error = the torque imbalance. Gravity-only excitation cannot show
// this: on two-link the drive only ever pulls against gravity, so the +q tendon of joint 1 is
// never needed during the gain phase. Returns the failure reason, empty when both tendons pull.
std::string antagonism_test(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly) {
  const CalibrationOptions& o = m.options;
  const auto u = static_cast<std::size_t>(j);
  const auto& tr = m.description.joints[u].transmission;
  const double kp = o.stiffness_fraction * m.max_torque_n_m[u];
  const double expected_n_m = o.antagonism_current_a * tr.torque_constant_n_m_per_a /
                              tr.motor_capstan_radius_m * tr.joint_drum_radius_m;
  // 0.5 s settle, 0.2 s ramp up, 0.8 s hold, 0.2 s ramp down, 0.3 s settle.
  constexpr double kRampUp = 0.5, kHold = 0.7, kRampDown = 1.5, kRampEnd = 1.7, kEnd = 2.0;
  double before_sum = 0.0, during_sum = 0.0;
  long before_n = 0, during_n = 0;
  const bool completed = run_pd(
      m, io, {j}, kEnd, [](std::size_t, double) { return ReferenceSample{}; },
      [&](std::size_t, double t, const ReferenceSample& r) {
        double level = 0.0;
        if (t >= kRampUp && t < kHold) level = (t - kRampUp) / (kHold - kRampUp);
        if (t >= kHold && t < kRampDown) level = 1.0;
        if (t >= kRampDown && t < kRampEnd) level = 1.0 - (t - kRampDown) / (kRampEnd - kRampDown);
        io.set_cocontraction(j, level * o.antagonism_current_a);
        if (io.valid(j) && t >= 0.25 && t < kRampUp) {
          before_sum += io.scaled(j);
          ++before_n;
        }
        if (io.valid(j) && t >= kHold + 0.4 && t < kRampDown) {
          during_sum += io.scaled(j);
          ++during_n;
        }
        return evaluate_polynomial(poly, r.position);
      },
      nullptr);
  io.set_cocontraction(j, 0.0);
  if (!completed || before_n < 50 || during_n < 50 || !(expected_n_m > 0.0)) return {};
  const double imbalance_n_m = kp * (during_sum / static_cast<double>(during_n) -
                                     before_sum / static_cast<double>(before_n));
  if (std::abs(imbalance_n_m) <= o.antagonism_max_fraction * expected_n_m) return {};
  char text[256];
  std::snprintf(text, sizeof text,
                "antagonism test: %.2f A on both motors moved the joint with %.3f N m (%.0f %% of "
                "one tendon's pull): the tendon pulling towards %s q does not hold tension "
                "(broken)",
                o.antagonism_current_a, imbalance_n_m,
                100.0 * std::abs(imbalance_n_m) / expected_n_m, imbalance_n_m < 0.0 ? "+" : "-");
  return text;
}

// Backlash probe (load-reversal dither). A cable that slips on its drum leaves free play between
// motor and link; it shows only while the tendon load changes sign, and the gain phase never
// reverses it on two-link (the drive always pulls against gravity). At the pose of least gravity
// load inside the swept range, a sinusoidal torque of reversal_load_ratio times that load is
// added to the PD hold, so the load reverses once a period. A tight transmission answers almost
// linearly; free play adds a dead interval and an impact at each reversal, and with them
// harmonics, rattle and wander. The result is the RMS of the velocity response left after its
// mean and fundamental are removed, divided by the fundamental amplitude (dimensionless, NaN
// when the probe could not run). It includes the sensor noise, so it has no absolute threshold:
// the diagnostics watch it against the joint's own healthy baseline.
double reversal_probe(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly,
                      double visited_min, double visited_max) {
  const CalibrationOptions& o = m.options;
  const auto u = static_cast<std::size_t>(j);
  const double low = visited_min + o.reversal_margin_scaled;
  const double high = visited_max - o.reversal_margin_scaled;
  if (!(high > low)) return kNan;
  constexpr int kGrid = 200;
  double pose = low;
  double load = std::abs(evaluate_polynomial(poly, low));
  for (int i = 1; i <= kGrid; ++i) {
    const double s = low + (high - low) * static_cast<double>(i) / kGrid;
    const double g = std::abs(evaluate_polynomial(poly, s));
    if (g < load) {
      load = g;
      pose = s;
    }
  }
  const double max_torque = m.max_torque_n_m[u];
  const double amplitude =
      std::clamp(o.reversal_load_ratio * load, o.reversal_min_fraction * max_torque,
                 o.reversal_max_fraction * max_torque);
  if (!move_to(m, io, j, pose, poly)) return kNan;
  const double omega = 2.0 * std::numbers::pi * o.reversal_frequency_hz;
  const double period_s = 1.0 / o.reversal_frequency_hz;
  const double ramp_s = 2.0 * period_s;
  const double measure_from_s = ramp_s + 3.0 * period_s;
  const double end_s = measure_from_s + o.reversal_periods * period_s;
  // Sums of the least-squares fit of mean + sin + cos to the velocity, samples inside the window.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d projection = Eigen::Vector3d::Zero();
  double sum_sq = 0.0;
  long count = 0;
  const bool completed = run_pd(
      m, io, {j}, end_s,
      [&](std::size_t, double) {
        return ReferenceSample{pose, 0.0, 0.0};
      },
      [&](std::size_t, double t, const ReferenceSample& r) {
        if (t >= measure_from_s && io.valid(j)) {
          const Eigen::Vector3d phi(1.0, std::sin(omega * t), std::cos(omega * t));
          const double v = io.scaled_rate(j);
          normal += phi * phi.transpose();
          projection += phi * v;
          sum_sq += v * v;
          ++count;
        }
        const double level = std::min(1.0, t / ramp_s);
        return evaluate_polynomial(poly, r.position) + level * amplitude * std::sin(omega * t);
      },
      nullptr);
  (void)move_to(m, io, j, 0.0, poly);
  const long wanted = std::lround(o.reversal_periods * period_s / m.description.period_s);
  if (!completed || count < wanted / 2) return kNan;
  const Eigen::Vector3d x = normal.ldlt().solve(projection);
  const double fundamental = std::hypot(x(1), x(2));
  const double residual_sq = std::max(0.0, sum_sq - x.dot(projection));
  if (!(fundamental > 0.0)) return kNan;
  return std::sqrt(residual_sq / static_cast<double>(count)) / fundamental;
}

std::vector<int> observable_joints(const CalibrationModel& m) {
  std::vector<int> v;
  for (int j = 0; j < m.description.joint_count(); ++j) {
    if (m.unobservable_reason[static_cast<std::size_t>(j)].empty()) v.push_back(j);
  }
  return v;
}

void lock_all(plant::HardwareInterface& hw, int n) {
  for (int j = 0; j < n; ++j) (void)hw.lock(j);
}

// Paper phase 2 on a planar two-link chain: both joints on triangle waves, the composite adaptive
// law on the eq (11) expansion with the gains known, 9 parameters: a constant inertia matrix,
// viscous terms and (P1, Q1, P2, Q2) with P cos(phi) - Q sin(phi) = X cos(phi + E). The offsets
// follow from E1 = atan2(Q1, P1) and E12 = atan2(Q2, P2) and the known structure.
OffsetFit run_paper_offset_phase(const CalibrationModel& m, CalibrationData& data, Io& io,
                                 const std::vector<int>& moving, const std::vector<double>& gains,
                                 const std::vector<double>& coulomb_in, CalibrationResult& result) {
  OffsetFit fit;
  const CalibrationOptions& o = m.options;
  const int n = m.description.joint_count();
  if (moving.size() != 2 || moving[0] != 0 || moving[1] != 1) {
    fit.reason = "the paper's offset phase needs both joints of the two-link chain";
    return fit;
  }
  const double dt = m.description.period_s;
  const PlanarAngles& pa = m.planar;
  double a[2], sign[2], qc[2];
  for (int j = 0; j < 2; ++j) {
    const auto u = static_cast<std::size_t>(j);
    a[j] = gains[u] * kRadPerDeg * m.scaling[u].half_range_v;
    sign[j] = gains[u] >= 0.0 ? 1.0 : -1.0;
    qc[j] = m.scaling[u].center_v;
    (void)io.hw().unlock(j);
  }
  const double lambda = o.sliding_bandwidth_rad_per_s;
  const double eps = o.coulomb_velocity_scale;
  TriangleExcitation ex[2];
  for (int j = 0; j < 2; ++j) {
    ex[j].low = -o.range_fraction;
    ex[j].high = o.range_fraction;
    ex[j].period_s = o.offset_period_s * (1.0 + 0.29 * j);
    ex[j].corner_blend_s = o.offset_corner_blend_s;
    ex[j].soft_start_s = o.offset_soft_start_s;
    ex[j].start = io.scaled(j);
  }
  constexpr int p = 9;
  CompositeAdaptiveModel law_model = o.law;
  law_model.initial_gain = o.offset_initial_gain;
  law_model.validate(p);
  CompositeAdaptiveData law;
  initialise(law_model, law, p);
  const LagFilterModel fm =
      LagFilterModel::make(o.regressor_filter_omega_rad_per_s, o.regressor_filter_stages, dt);
  LagFilterData fd;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFilterChannels, 1> inputs(8);
  RegressorMatrix y = RegressorMatrix::Zero(2, p), w = RegressorMatrix::Zero(2, p);
  RowVector sigma(2), tau_f(2);
  MaskGuard g;
  g.mask[0] = g.mask[1] = true;
  const auto steps = static_cast<long>(std::llround(o.offset_phase_s / dt));
  const auto average_from =
      static_cast<long>(std::llround((o.offset_phase_s - 2.0 * o.offset_period_s) / dt));
  const auto trace_every =
      std::max(1L, static_cast<long>(std::llround(1.0 / (o.trace_rate_hz * dt))));
  ParameterVector sum = ParameterVector::Zero(p);
  long summed = 0;
  double prev[2] = {0.0, 0.0};
  const double phase_start = io.sim_time_s;
  double coulomb[2];
  for (int j = 0; j < 2; ++j) coulomb[j] = coulomb_in[static_cast<std::size_t>(j)];
  long k = 0;
  (void)data;
  for (; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    io.read(g.mask);
    double s[2], sd[2], sdr[2], sddr[2];
    bool ok = true;
    for (int j = 0; j < 2; ++j) {
      s[j] = io.scaled(j);
      sd[j] = io.scaled_rate(j);
      const ReferenceSample r = evaluate(ex[j], t);
      const double e = s[j] - r.position;
      const double ed = sd[j] - r.velocity;
      sigma(j) = ed + lambda * e;
      sdr[j] = r.velocity - lambda * e;
      sddr[j] = r.acceleration - lambda * ed;
      ok = ok && check_joint(m, io, j, e, r.velocity, dt);
    }
    if (!ok) break;
    const double phi1 = a[0] * s[0];
    const double phi12 = phi1 + a[1] * s[1];
    const double c1 = std::cos(phi1), s1 = std::sin(phi1), c12 = std::cos(phi12),
                 s12 = std::sin(phi12);
    // Parameters: constant inertia matrix (m11, m12, m22) and viscous terms in scaled units,
    // then the gravity coefficients (P1, Q1, P2, Q2).
    y.setZero();
    y(0, 0) = sddr[0];
    y(0, 1) = sign[0] * a[1] * sddr[1];
    y(1, 1) = sign[1] * a[0] * sddr[0];
    y(1, 2) = sddr[1];
    y(0, 3) = sdr[0];
    y(1, 4) = sdr[1];
    y(0, 5) = sign[0] * c1;
    y(0, 6) = -sign[0] * s1;
    y(0, 7) = sign[0] * c12;
    y(0, 8) = -sign[0] * s12;
    y(1, 7) = sign[1] * c12;
    y(1, 8) = -sign[1] * s12;
    for (int j = 0; j < 2; ++j) {
      double tau = 0.0;
      for (int i = 0; i < p; ++i) tau += y(j, i) * law.estimate(i);
      const double kp = o.stiffness_fraction * m.max_torque_n_m[static_cast<std::size_t>(j)];
      io.torque()(j) = tau - kp / lambda * sigma(j) + coulomb[j] * std::tanh(sdr[j] / eps);
    }
    if (!io.write(g.mask)) break;
    double aligned[2];
    for (int j = 0; j < 2; ++j) {
      const double applied = io.torque()(j);
      aligned[j] = k == 0 ? applied : 0.5 * (applied + prev[j]);
      prev[j] = applied;
    }
    inputs << s[0], s[1], c1, s1, c12, s12, aligned[0] - coulomb[0] * std::tanh(sd[0] / eps),
        aligned[1] - coulomb[1] * std::tanh(sd[1] / eps);
    step(fm, fd, inputs);
    w.setZero();
    const double acc0 = output_acceleration(fm, fd, 0, s[0]);
    const double acc1 = output_acceleration(fm, fd, 1, s[1]);
    w(0, 0) = acc0;
    w(0, 1) = sign[0] * a[1] * acc1;
    w(1, 1) = sign[1] * a[0] * acc0;
    w(1, 2) = acc1;
    w(0, 3) = output_rate(fm, fd, 0, s[0]);
    w(1, 4) = output_rate(fm, fd, 1, s[1]);
    w(0, 5) = sign[0] * output(fm, fd, 2);
    w(0, 6) = -sign[0] * output(fm, fd, 3);
    w(0, 7) = sign[0] * output(fm, fd, 4);
    w(0, 8) = -sign[0] * output(fm, fd, 5);
    w(1, 7) = sign[1] * output(fm, fd, 4);
    w(1, 8) = -sign[1] * output(fm, fd, 5);
    tau_f << output(fm, fd, 6), output(fm, fd, 7);
    if (io.valid(0) && io.valid(1) && k > 50) {
      if (!update(law_model, law, y, sigma, w, tau_f) || law.estimate.norm() > 1e6) {
        io.stats(0).diverged = io.stats(1).diverged = true;
        io.stats(0).abort_cause = io.stats(1).abort_cause = FailureCause::kEstimateDiverged;
        io.stats(0).abort_reason = io.stats(1).abort_reason =
            "the adaptive offset estimates grew without bound";
        break;
      }
    }
    if (k >= average_from) {
      sum += law.estimate;
      ++summed;
    }
    if (k % trace_every == 0) {
      TracePoint tp;
      tp.time_s = io.sim_time_s - phase_start;
      tp.joint = 0;
      tp.phase = "offset";
      tp.parameters.assign(law.estimate.data(), law.estimate.data() + p);
      result.trace.push_back(std::move(tp));
    }
    io.sim_time_s += dt;
  }
  // Back to mid-range with the estimated gravity, then lock.
  const ParameterVector est = summed > 0 ? ParameterVector(sum / static_cast<double>(summed))
                                         : ParameterVector(law.estimate);
  {
    const double from0 = io.scaled(0), from1 = io.scaled(1);
    std::vector<JointStats> saved{io.stats(0), io.stats(1)};
    (void)run_pd(
        m, io, moving, o.move_s,
        [&](std::size_t i, double t) {
          return quintic_move(i == 0 ? from0 : from1, 0.0, o.move_s, t);
        },
        [&](std::size_t i, double, const ReferenceSample&) {
          const double f1 = a[0] * io.scaled(0);
          const double f12 = f1 + a[1] * io.scaled(1);
          const double g2 = est(7) * std::cos(f12) - est(8) * std::sin(f12);
          if (i == 0) return sign[0] * (est(5) * std::cos(f1) - est(6) * std::sin(f1) + g2);
          return sign[1] * g2;
        },
        nullptr);
    io.stats(0) = saved[0];
    io.stats(1) = saved[1];
    lock_all(io.hw(), n);
  }
  if (k < steps) {
    fit.reason = "the offset phase was aborted";
    return fit;
  }
  const double e1 = std::atan2(est(6), est(5));
  const double e12 = std::atan2(est(8), est(7));
  const double b1 = e1 - pa.rho[0] - pa.com[0] + pa.gravity + std::numbers::pi / 2.0;
  const double b2 =
      e12 - b1 - pa.rho[0] - pa.rho[1] - pa.com[1] + pa.gravity + std::numbers::pi / 2.0;
  fit.ok = true;
  fit.offset_deg.assign(static_cast<std::size_t>(n), 0.0);
  fit.offset_sd_deg.assign(static_cast<std::size_t>(n), kNan);
  fit.offset_identifiable.assign(static_cast<std::size_t>(n), true);
  const double beta1 = b1 - gains[0] * kRadPerDeg * qc[0];
  const double beta2 = b2 - gains[1] * kRadPerDeg * qc[1];
  fit.offset_deg[0] = std::remainder(beta1, 2.0 * std::numbers::pi) / kRadPerDeg;
  fit.offset_deg[1] = std::remainder(beta2, 2.0 * std::numbers::pi) / kRadPerDeg;
  fit.blocks = 0;
  const double gn = m.description.gravity_m_per_s2.norm();
  fit.first_moment_kg_m = {std::hypot(est(5), est(6)) / gn, std::hypot(est(7), est(8)) / gn};
  return fit;
}

}  // namespace

CalibrationResult calibrate(const CalibrationModel& m, CalibrationData& data,
                            plant::HardwareInterface& hw, const std::stop_token& stop) {
  const CalibrationOptions& o = m.options;
  const int n = m.description.joint_count();
  const double dt = m.description.period_s;
  if (hw.joint_count() != n) {
    throw std::invalid_argument("calibrate: the hardware has " + std::to_string(hw.joint_count()) +
                                " joints, the model " + std::to_string(n));
  }
  CalibrationResult result;
  result.device = m.description.name;
  result.method = std::string(to_string(o.method));
  result.joints.resize(static_cast<std::size_t>(n));
  data.sweeps.resize(static_cast<std::size_t>(n));
  const auto trace_capacity = static_cast<std::size_t>(o.gain_phase_s * o.trace_rate_hz) + 8;
  data.trace_time.clear();
  data.trace_time.reserve(trace_capacity);
  data.trace_values.assign(trace_capacity,
                           std::vector<double>(static_cast<std::size_t>(kMaxParameters)));
  Io io(m, hw, stop);
  lock_all(hw, n);
  // After a stop: brake every joint and hand back a result that claims nothing.
  const auto interrupted = [&] {
    lock_all(hw, n);
    result.interrupted = true;
    result.status = "interrupted";
    result.sim_time_s = io.sim_time_s;
    result.gravity_model.clear();
    for (int j = 0; j < n; ++j) {
      JointResult& jr = result.joints[static_cast<std::size_t>(j)];
      jr = JointResult{};
      jr.joint = j + 1;
      jr.reason = "interrupted by a stop request";
    }
    return result;
  };

  struct PerJoint {
    bool phase1_ok = false;
    FrictionFit friction;
    GainPhaseOutcome gain;
    PolynomialRecovery recovery;
    CosineFit cosine;
    double gain_deg_per_v = kNan;
    double gain_sd = kNan;
    double gravity_offset_deg = kNan;
    double lock_v = 0.0;
    std::string failure;
    FailureCause failure_cause = FailureCause::kNone;
    JointStatus failure_status = JointStatus::kNotConverged;
    int gain_attempts = 1;
    std::string tendon_failure;  ///< what the antagonism test found (empty: both tendons pull)
    double reversal_distortion = kNan;  ///< what the backlash probe measured
  };
  std::vector<PerJoint> pj(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    pj[static_cast<std::size_t>(j)].lock_v = m.scaling[static_cast<std::size_t>(j)].center_v;

  const std::vector<int> observable = observable_joints(m);
  // Every joint rests at mid-range while the others are calibrated.
  {
    MaskGuard g;
    io.read(g.mask);
  }
  for (int j : observable) {
    if (io.stopped()) return interrupted();
    const auto u = static_cast<std::size_t>(j);
    PerJoint& J = pj[u];
    (void)hw.unlock(j);
    // Friction identification under PD control at two speeds.
    const double friction_s =
        2 * o.friction_soft_start_s +
        o.friction_periods * (o.friction_slow_period_s + o.friction_fast_period_s);
    prepare_segment(data.friction, n, {j}, static_cast<std::size_t>(friction_s / dt) + 4);
    data.friction.first = static_cast<std::size_t>(o.friction_soft_start_s / dt);
    bool ok = true;
    for (int speed = 0; speed < 2 && ok; ++speed) {
      TriangleExcitation ex;
      ex.low = -o.range_fraction;
      ex.high = o.range_fraction;
      ex.period_s = speed == 0 ? o.friction_slow_period_s : o.friction_fast_period_s;
      ex.corner_blend_s = o.corner_blend_s;
      ex.soft_start_s = o.friction_soft_start_s;
      ex.start = io.scaled(j);
      ok = run_pd(
          m, io, {j}, o.friction_soft_start_s + o.friction_periods * ex.period_s,
          [&](std::size_t, double t) { return evaluate(ex, t); },
          [](std::size_t, double, const ReferenceSample&) { return 0.0; }, &data.friction);
    }
    if (ok) {
      J.friction = fit_friction(series_of(data.friction, m, 0, o.block_s), o.batch);
    }
    const double coulomb = J.friction.ok ? std::max(0.0, J.friction.coulomb_n_m) : 0.0;
    const auto relabel_trace = [&](const char* to) {
      for (TracePoint& tp : result.trace) {
        if (tp.joint == j + 1 && tp.phase == "gain") tp.phase = to;
      }
    };
    // A move to rest at mid-range between phases; its samples do not count in the joint's
    // statistics (they describe the phases).
    const auto rest_at_mid_range = [&](const Eigen::VectorXd& poly) {
      const JointStats saved = io.stats(j);
      const bool moved = move_to(m, io, j, 0.0, poly);
      io.stats(j) = saved;
      return moved;
    };
    // The friction phase ends at mid-range at full speed; every gain run (the first and a
    // repeat alike) starts at rest there, so the runs of successive cycles start alike.
    if (ok && o.gain_start_from_rest) ok = rest_at_mid_range(Eigen::VectorXd::Zero(1));
    for (int w = 0; ok && w < o.gain_warmup_runs; ++w) {
      J.gain = run_gain_phase(m, data, io, j, coulomb, result);  // reported if it fails
      ok = J.gain.completed;
      relabel_trace("gain_warmup");
    }
    if (ok) {
      J.gain = run_gain_phase(m, data, io, j, coulomb, result);
      ok = J.gain.completed;
      for (int attempt = 2;
           ok && std::isnan(J.gain.converged_at_s) && attempt <= o.gain_phase_attempts; ++attempt) {
        relabel_trace("gain_unsettled");  // kept in the result, marked: nothing is lost
        // The repeat starts from mid-range like the first run: started where the first run
        // ended, its sweeps covered another phase of the triangle and the fitted gain and offset
        // moved by several times their cycle-to-cycle spread (a false drift alarm).
        (void)rest_at_mid_range(J.gain.final_estimate.tail(o.polynomial_degree + 1));
        J.gain = run_gain_phase(m, data, io, j, coulomb, result);
        ok = J.gain.completed;
        J.gain_attempts = attempt;
      }
    }
    if (ok) {
      const Eigen::VectorXd poly = J.gain.final_estimate.tail(o.polynomial_degree + 1);
      J.recovery = recover_gain_offset(poly, m.scaling[u], J.gain.visited_min, J.gain.visited_max);
      if (o.refine) {
        const double h = m.scaling[u].half_range_v;
        const double k0 =
            J.recovery.ok ? std::abs(J.recovery.gain_deg_per_v) * kRadPerDeg * h : 1.0;
        J.cosine = fit_cosine(series_of(data.sweeps[u], m, 0, o.block_s), o.batch, k0,
                              J.recovery.ok ? 1.3 : 3.0);
      }
    }
    // Return to mid-range under PD with the polynomial's gravity feed-forward, then lock.
    if (!io.stats(j).stuck) {
      // Without a completed gain phase there is no gravity model to feed forward.
      const Eigen::VectorXd poly =
          ok && J.gain.final_estimate.size() > 0
              ? Eigen::VectorXd(J.gain.final_estimate.tail(o.polynomial_degree + 1))
              : Eigen::VectorXd::Zero(1);
      const JointStats saved = io.stats(j);
      (void)move_to(m, io, j, 0.0, poly);
      if (ok && o.antagonism_current_a > 0.0) {
        J.tendon_failure = antagonism_test(m, io, j, poly);
      }
      if (ok && J.tendon_failure.empty() && o.reversal_load_ratio > 0.0) {
        J.reversal_distortion =
            reversal_probe(m, io, j, poly, J.gain.visited_min, J.gain.visited_max);
      }
      io.stats(j) = saved;
    }
    (void)hw.lock(j);
    {
      MaskGuard g;
      io.read(g.mask);
      J.lock_v = io.volts(j);
    }
    const JointStats& st = io.stats(j);
    if (!ok) {
      J.failure = st.abort_reason.empty() ? "the gain phase did not complete" : st.abort_reason;
      J.failure_cause = st.abort_cause == FailureCause::kNone ? FailureCause::kGainPhaseIncomplete
                                                              : st.abort_cause;
      J.failure_status = st.diverged ? JointStatus::kDiverged : JointStatus::kNotConverged;
      continue;
    }
    if (o.refine) {
      if (!J.cosine.ok) {
        J.failure = "the cosine refinement found no gain inside the search interval";
        J.failure_cause = FailureCause::kGainNotFound;
        continue;
      }
      const double h = m.scaling[u].half_range_v;
      J.gain_deg_per_v = J.cosine.sign_alpha * J.cosine.rate_rad_per_unit / kRadPerDeg / h;
      J.gain_sd = J.cosine.rate_sd / kRadPerDeg / h;
    } else {
      if (!J.recovery.ok) {
        J.failure = J.recovery.reason;
        J.failure_cause = FailureCause::kGainNotFound;
        continue;
      }
      J.gain_deg_per_v = J.recovery.gain_deg_per_v;
    }
    J.phase1_ok = true;
  }

  if (io.stopped()) return interrupted();
  // Offsets together.
  std::vector<int> moving;
  for (int j : observable) {
    if (pj[static_cast<std::size_t>(j)].phase1_ok) moving.push_back(j);
  }
  std::vector<double> gains(static_cast<std::size_t>(n), 0.0);
  std::vector<double> init_offsets(static_cast<std::size_t>(n), 0.0);
  std::vector<bool> free(static_cast<std::size_t>(n), false);
  for (int j : moving) {
    const auto u = static_cast<std::size_t>(j);
    gains[u] = pj[u].gain_deg_per_v;
    free[u] = true;
  }
  // Initial offsets, proximal to distal: the CAD centre of mass direction of each joint's own
  // link, with the proximal joints at their (estimated) lock angles, must reproduce the phase of
  // the sweep's gravity torque; of the two mirror solutions the one whose mid-range angle is
  // nearer the kinematic zero is taken (the device's range is built around it).
  {
    ChainData cd;
    GravityRegressor a;
    for (int j : moving) {
      const auto u = static_cast<std::size_t>(j);
      const PerJoint& J = pj[u];
      double psi = 0.0;
      if (J.cosine.ok) {
        psi = J.cosine.phase_rad;
      } else if (J.recovery.ok) {
        // G(s) = R cos(k s - psi) has its maximum at k s = psi; a minimum sits half a turn away.
        const double k = std::abs(J.gain_deg_per_v) * kRadPerDeg * m.scaling[u].half_range_v;
        psi =
            k * J.recovery.extremum_s - (J.recovery.gain_deg_per_v >= 0.0 ? 0.0 : std::numbers::pi);
      }
      const double alpha_rad = J.gain_deg_per_v * kRadPerDeg;
      const double qc = m.scaling[u].center_v;
      Eigen::VectorXd theta(n);
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        theta(i) = (gains[ui] * pj[ui].lock_v + init_offsets[ui]) * kRadPerDeg;
      }
      double tc[2] = {0.0, 0.0};
      for (int branch = 0; branch < 2; ++branch) {
        theta(j) = branch == 0 ? 0.0 : std::numbers::pi / 2.0;
        forward_kinematics(m.chain, cd, theta);
        gravity_regressor(m.chain, cd, a);
        // Own-link term only (the first term of this joint).
        int term = 0;
        while (m.chain.term_joint[static_cast<std::size_t>(term)] != j) ++term;
        tc[branch] = a(j, term);
      }
      const double chi = std::atan2(tc[1], tc[0]);
      double beta_pos = chi - psi - std::abs(alpha_rad) * qc;  // alpha > 0 branch
      double beta_neg = chi + std::numbers::pi + psi + std::abs(alpha_rad) * qc;  // alpha < 0
      const double centre_pos =
          std::remainder(std::abs(alpha_rad) * qc + beta_pos, 2 * std::numbers::pi);
      const double centre_neg =
          std::remainder(-std::abs(alpha_rad) * qc + beta_neg, 2 * std::numbers::pi);
      const bool negative = std::abs(centre_neg) < std::abs(centre_pos);
      gains[u] = (negative ? -1.0 : 1.0) * std::abs(J.gain_deg_per_v);
      pj[u].gain_deg_per_v = gains[u];
      init_offsets[u] =
          std::remainder(negative ? beta_neg : beta_pos, 2 * std::numbers::pi) / kRadPerDeg;
    }
  }
  OffsetFitInput fin;
  fin.chain = &m.chain;
  fin.scaling = m.scaling;
  fin.gain_deg_per_v = gains;
  fin.initial_offset_deg = init_offsets;
  fin.estimate_offset = free;
  fin.dt_s = dt;
  fin.block_s = o.block_s;
  std::vector<const RecordedSegment*> segs;
  for (int j : moving) segs.push_back(&data.sweeps[static_cast<std::size_t>(j)]);
  OffsetFit final_fit;
  if (!moving.empty() && o.method == Method::kDefault) {
    final_fit = fit_offsets(fin, segs, o.batch);
  } else if (!moving.empty()) {
    std::vector<double> coulomb(static_cast<std::size_t>(n), 0.0);
    for (int j : moving) {
      const auto& f = pj[static_cast<std::size_t>(j)].friction;
      coulomb[static_cast<std::size_t>(j)] = f.ok ? std::max(0.0, f.coulomb_n_m) : 0.0;
    }
    final_fit = run_paper_offset_phase(m, data, io, moving, gains, coulomb, result);
  }
  if (io.stopped()) return interrupted();
  // Assemble the per-joint results and verdicts.
  bool all_ok = true;
  for (int j = 0; j < n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    JointResult& jr = result.joints[u];
    const PerJoint& J = pj[u];
    jr.joint = j + 1;
    if (!m.unobservable_reason[u].empty()) {
      jr.status = JointStatus::kUnobservable;
      jr.cause = FailureCause::kStructurallyUnobservable;
      jr.reason = m.unobservable_reason[u];
      continue;
    }
    const JointStats& st = io.stats(j);
    const double h = m.scaling[u].half_range_v;
    if (J.friction.ok) {
      jr.coulomb_friction_n_m = J.friction.coulomb_n_m;
    }
    jr.max_current_fraction = st.max_current_fraction;
    jr.reversal_distortion = J.reversal_distortion;
    if (J.gain.final_estimate.size() > 0) {
      const Eigen::VectorXd poly = J.gain.final_estimate.tail(o.polynomial_degree + 1);
      jr.polynomial.assign(poly.data(), poly.data() + poly.size());
      jr.converged_after_s = J.gain.settled_after_s;
    }
    jr.gain_deg_per_v = J.gain_deg_per_v;
    if (std::isfinite(J.gain_sd) && J.cosine.ok) {
      const double t = student_t_975(std::max(1, J.cosine.blocks - 1));
      jr.gain_ci95_deg_per_v = {J.gain_deg_per_v - t * J.gain_sd, J.gain_deg_per_v + t * J.gain_sd};
    }
    const double abs_rate =
        std::isfinite(J.gain_deg_per_v) ? std::abs(J.gain_deg_per_v) * kRadPerDeg * h : kNan;
    if (J.cosine.ok) {
      jr.gravity_moment_n_m = J.cosine.amplitude_n_m;
      jr.inertia_kg_m2 = J.cosine.inertia_n_m_s2 / abs_rate;
      jr.torque_residual_rms_n_m = J.cosine.residual_rms_n_m;
      jr.viscous_friction_n_m_s_per_rad = J.cosine.viscous_n_m_s / abs_rate;
    } else if (J.gain.final_estimate.size() > 0) {
      jr.gravity_moment_n_m = J.recovery.ok ? J.recovery.amplitude_n_m : kNan;
      jr.inertia_kg_m2 = J.gain.final_estimate(0) / abs_rate;
      jr.viscous_friction_n_m_s_per_rad = J.gain.final_estimate(1) / abs_rate;
      jr.torque_residual_rms_n_m = J.gain.prediction_rms_n_m;
    }
    if (final_fit.ok && J.phase1_ok) {
      jr.offset_deg = final_fit.offset_deg[u];
      if (u < final_fit.offset_split_deg.size())
        jr.offset_split_deg = final_fit.offset_split_deg[u];
      if (o.refine && final_fit.blocks > 1) {
        const double t = student_t_975(std::max(1, final_fit.blocks - 1));
        // The up/down half-difference is a standard uncertainty of the model error (GUM type B),
        // combined with the statistical one: without it beta1's interval covered the truth in
        // 81 of 100 seeds (a +0.013 deg model bias), with it 99.
        const double split = std::isfinite(jr.offset_split_deg) ? jr.offset_split_deg : 0.0;
        const double sd = std::hypot(final_fit.offset_sd_deg[u], 0.5 * split);
        jr.offset_ci95_deg = {jr.offset_deg - t * sd, jr.offset_deg + t * sd};
      }
    }

    // Verdict, most specific cause first.
    const double samples = static_cast<double>(std::max(1L, st.samples));
    const double bad_fraction = static_cast<double>(st.bad) / samples;
    const double sat_fraction = static_cast<double>(st.current_saturated) / samples;
    if (st.stuck) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = st.abort_cause;
      jr.reason = st.abort_reason;
    } else if (!J.tendon_failure.empty()) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kTendonAntagonism;
      jr.reason = J.tendon_failure;
    } else if (bad_fraction > o.max_bad_sample_fraction) {
      jr.status = JointStatus::kSaturated;
      jr.cause = FailureCause::kInvalidSamples;
      jr.reason = std::to_string(100.0 * bad_fraction) +
                  " % of the sensor samples were invalid or saturated";
    } else if (sat_fraction > o.max_current_saturation_fraction) {
      jr.status = JointStatus::kSaturated;
      jr.cause = FailureCause::kCurrentSaturated;
      jr.reason = "the motors were at their current limit for " +
                  std::to_string(100.0 * sat_fraction) + " % of the samples";
    } else if (!J.phase1_ok) {
      jr.status = J.failure_status;
      jr.cause = J.failure_cause;
      jr.reason = J.failure;
    } else if (std::isfinite(jr.gravity_moment_n_m) &&
               jr.gravity_moment_n_m < o.min_gravity_fraction * m.max_torque_n_m[u]) {
      jr.status = JointStatus::kUnobservable;
      jr.cause = FailureCause::kGravityTooSmall;
      jr.reason = "the measured gravity torque amplitude is too small to excite the joint";
    } else if (std::isnan(J.gain.converged_at_s)) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kNotSettled;
      jr.reason = "the adaptive estimates were still changing at the end of the gain phase (" +
                  std::to_string(J.gain_attempts) + " attempt" + (J.gain_attempts > 1 ? "s" : "") +
                  ")";
    } else if (!final_fit.ok) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kOffsetFitFailed;
      jr.reason = "offset fit failed: " + final_fit.reason;
    } else if (!final_fit.offset_identifiable[u]) {
      jr.status = JointStatus::kUnobservable;
      jr.cause = FailureCause::kOffsetNotIdentifiable;
      jr.reason = "the offset cannot be separated from the centre of mass direction";
    } else if (o.refine && std::abs(J.gain_sd * 2.0 / J.gain_deg_per_v) > o.max_relative_gain_ci) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kGainIntervalTooWide;
      jr.reason = "the gain's 95 % interval is wider than " +
                  std::to_string(100.0 * o.max_relative_gain_ci) + " %";
    } else if (std::isfinite(jr.torque_residual_rms_n_m) && std::isfinite(jr.gravity_moment_n_m) &&
               jr.torque_residual_rms_n_m > o.max_residual_fraction * jr.gravity_moment_n_m) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kResidualTooLarge;
      jr.reason = "the torque residual is too large for the gravity model";
    } else if (o.refine && J.recovery.ok &&
               std::abs(std::abs(J.recovery.gain_deg_per_v) / std::abs(J.gain_deg_per_v) - 1.0) >
                   0.05) {
      jr.status = JointStatus::kNotConverged;
      jr.cause = FailureCause::kGainsDisagree;
      jr.reason = "the adaptive and batch gains disagree by more than 5 %";
    } else {
      jr.status = JointStatus::kConverged;
      if (J.gain_attempts > 1) {
        jr.reason = "converged on gain phase attempt " + std::to_string(J.gain_attempts) +
                    " (the earlier run had not settled)";
      }
    }
    if (jr.status != JointStatus::kConverged && jr.status != JointStatus::kUnobservable) {
      all_ok = false;
    }
  }
  if (final_fit.ok &&
      final_fit.first_moment_kg_m.size() == static_cast<std::size_t>(m.chain.terms)) {
    for (int c = 0; c < m.chain.terms; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      GravityTerm term;
      term.joint = m.chain.term_joint[uc] + 1;
      term.direction = {m.chain.term_direction[uc].x(), m.chain.term_direction[uc].y(),
                        m.chain.term_direction[uc].z()};
      term.first_moment_kg_m = final_fit.first_moment_kg_m[uc];
      result.gravity_model.push_back(term);
    }
  }
  result.status = all_ok ? "ok" : "failed";
  result.sim_time_s = io.sim_time_s;
  return result;
}

CalibrationResult calibrate(plant::HardwareInterface& hardware, const CalibrationOptions& options,
                            const std::stop_token& stop) {
  const CalibrationModel model = make_calibration_model(hardware.description(), options);
  CalibrationData data;
  return calibrate(model, data, hardware, stop);
}

}  // namespace gravitas::estimator
