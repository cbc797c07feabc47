#pragma once
// The plumbing every calibration phase shares (internal to estimator/): the sensor reading, the
// command with its clipping and co-contraction, per-joint statistics, the safety checks of every
// moving phase and PD tracking of references. One Io per calibrate() call, on its stack.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "estimator/calibration.hpp"
#include "estimator/failure_cause.hpp"
#include "estimator/triangle_excitation.hpp"
#include "plant/demand.hpp"
#include "plant/hardware_interface.hpp"
#include "plant/transmission_map.hpp"

namespace gravitas::estimator::procedure {

inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
/// Samples at the start of an adaptive phase the law does not learn from: the filtered
/// regressor is still the lag filter's start-up transient (50 ms is 1.5 time constants at the
/// default 30 rad/s).
inline constexpr long kAdaptiveStartSamples = 50;
/// An adaptive estimate vector longer than this has diverged (healthy estimates are O(1-100)).
inline constexpr double kDivergedEstimateNorm = 1e6;
/// Commanded torques are clipped to this fraction of the datasheet maximum: a margin below the
/// drive's current limits, so the clip (counted as saturation) acts before they do.
inline constexpr double kTorqueHeadroom = 0.95;

struct JointStats {
  long samples = 0;
  long bad = 0;
  long current_saturated = 0;
  double max_current_fraction = 0.0;
  long same_run = 0;
  double run_anchor_v = kNan;
  double run_reference = 0.0;  ///< scaled reference when the current in-band run began
  double first_v = kNan;       ///< the joint's first valid reading while moving
  double max_travel_v = 0.0;   ///< the farthest valid reading from first_v
  bool stuck = false;
  double error_time_s = 0.0;
  bool diverged = false;
  FailureCause abort_cause = FailureCause::kNone;
  std::string abort_reason;
};

// Sensor reading, command and per-joint statistics: the plumbing every phase shares.
class Io {
 public:
  Io(const CalibrationModel& m, plant::HardwareInterface& hw, const std::stop_token& stop,
     CalibrationObserver* observer = nullptr)
      : m_(m), hw_(hw), stop_(stop), observer_(observer) {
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
        if (v) {
          if (std::isnan(s.first_v)) s.first_v = q;
          s.max_travel_v = std::max(s.max_travel_v, std::abs(q - s.first_v));
        }
        if (v && std::abs(q - s.run_anchor_v) <= m_.options.self_test.stuck_band_v) {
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
    if (stopped_) return false;
    if (stop_.stop_requested()) {
      stop(Interruption::kStopRequested, "interrupted by a stop request");
      return false;
    }
    if (observer_ != nullptr && sim_time_s >= next_report_s_) report(false);
    const int n = m_.description.joint_count();
    for (int j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (!moving_mask[u]) {
        torque_(j) = 0.0;
        continue;
      }
      const double limit = kTorqueHeadroom * m_.max_torque_n_m[u];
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
      if (m_.options.control.keep_tendons_taut && tr.torque_constant_n_m_per_a > 0.0) {
        const double floor_a =
            tr.pretension_n * tr.motor_capstan_radius_m / tr.torque_constant_n_m_per_a;
        const double low = std::min(command_.current_a_amp(j), command_.current_b_amp(j));
        const double high = std::max(command_.current_a_amp(j), command_.current_b_amp(j));
        const double lift = std::clamp(floor_a - low, 0.0, std::max(0.0, lim - high));
        command_.current_a_amp(j) += lift;
        command_.current_b_amp(j) += lift;
      }
      // The same current on both motors or it is no co-contraction: clipped per motor, the one
      // nearer its limit would add less and the difference would drive the joint (on six-dof's
      // wrist roll that read as a 41-48 % imbalance, a broken tendon, on 4 of 100 healthy units).
      const double extra = extra_cocontraction_a_[u];
      applied_cocontraction_a_[u] = 0.0;
      if (extra > 0.0) {
        const double high = std::max(command_.current_a_amp(j), command_.current_b_amp(j));
        const double applied = std::clamp(lim - high, 0.0, extra);
        command_.current_a_amp(j) += applied;
        command_.current_b_amp(j) += applied;
        applied_cocontraction_a_[u] = applied;
      }
      if (lim > 0.0) {
        stats_[u].max_current_fraction =
            std::max({stats_[u].max_current_fraction, command_.current_a_amp(j) / lim,
                      command_.current_b_amp(j) / lim});
      }
    }
    const plant::ReturnType sent = hw_.write(command_);
    if (sent == plant::ReturnType::kNotPermitted) {
      stop(Interruption::kTakenOver, "the device was taken over: motion is no longer permitted");
      return false;
    }
    if (sent != plant::ReturnType::kOk) {
      refused_ = true;
      for (int j = 0; j < n; ++j) {
        if (moving_mask[static_cast<std::size_t>(j)]) note_refusal(j, "command");
      }
      return false;
    }
    return true;
  }

  /// Current added to both motors of joint j on top of the torque's currents: no net torque
  /// while both tendons pull (the antagonism test).
  void set_cocontraction(int j, double amps) {
    extra_cocontraction_a_[static_cast<std::size_t>(j)] = amps;
  }
  /// What the last write added to both motors of joint j: the requested co-contraction, less
  /// where the motor nearer its current limit had no more headroom.
  [[nodiscard]] double applied_cocontraction(int j) const {
    return applied_cocontraction_a_[static_cast<std::size_t>(j)];
  }

  [[nodiscard]] double scaled(int j) const {
    return m_.scaling[static_cast<std::size_t>(j)].to_scaled(q_(j));
  }
  [[nodiscard]] double scaled_rate(int j) const {
    return qd_(j) / m_.scaling[static_cast<std::size_t>(j)].half_range_v;
  }
  [[nodiscard]] double volts(int j) const { return q_(j); }
  /// The last valid velocity reading of joint j, sensor volts per second.
  [[nodiscard]] double rate_v_per_s(int j) const { return qd_(j); }
  [[nodiscard]] bool valid(int j) const { return valid_[static_cast<std::size_t>(j)]; }
  plant::JointVector& torque() { return torque_; }
  [[nodiscard]] const plant::JointVector& position() const { return q_; }
  JointStats& stats(int j) { return stats_[static_cast<std::size_t>(j)]; }
  plant::HardwareInterface& hw() { return hw_; }
  /// A stop request, a refusal of motion or a take-over has been seen: no command has been
  /// written since.
  [[nodiscard]] bool stopped() const { return stopped_; }
  /// Why the run stopped (kNone while it goes on), for people, and at which device time.
  [[nodiscard]] Interruption interruption() const { return interruption_; }
  [[nodiscard]] const std::string& interruption_reason() const { return interruption_reason_; }
  [[nodiscard]] double interrupted_at_s() const { return interrupted_at_s_; }
  /// The device refused a command: the phase that sent it ended there.
  [[nodiscard]] bool refused() const { return refused_; }

  /// Lock and unlock through the hardware, remembering a refusal for the joint's verdict.
  void lock(int j) {
    if (hw_.lock(j) != plant::ReturnType::kOk) note_refusal(j, "lock");
  }
  /// Releases joint j's brake if the device permits motion; else nothing moves from here on
  /// (stopped() turns true, every later write() is refused) and the run ends interrupted.
  void unlock(int j) {
    if (stopped_) return;
    const plant::MotionPermission permission = hw_.is_motion_permitted();
    if (!permission.permitted) {
      stop(Interruption::kMotionNotPermitted,
           "motion is not permitted" +
               (permission.reason.empty() ? std::string() : ": " + permission.reason));
      return;
    }
    if (hw_.unlock(j) != plant::ReturnType::kOk) note_refusal(j, "unlock");
  }
  void lock_all() {
    for (int j = 0; j < m_.description.joint_count(); ++j) lock(j);
  }
  /// What the device refused for joint j (empty: nothing).
  [[nodiscard]] const std::string& refusal(int j) const {
    return refusals_[static_cast<std::size_t>(j)];
  }
  double sim_time_s = 0.0;

  /// A phase starts (`phase` a static string, `joint` 1-based or 0, `step` of `steps`): told to
  /// the observer at once, then every period_s() of simulated time while samples are written.
  void set_phase(int joint, std::string_view phase, int step, int steps) {
    progress_.joint = joint;
    progress_.phase = phase;
    progress_.step = step;
    progress_.steps = steps;
    if (observer_ != nullptr) report(true);
  }

 private:
  void report(bool changed) {
    progress_.time_s = sim_time_s;
    progress_.phase_changed = changed;
    observer_->on_progress(progress_);
    next_report_s_ = sim_time_s + observer_->period_s();
  }

  const CalibrationModel& m_;
  plant::HardwareInterface& hw_;
  std::stop_token stop_;
  bool stopped_ = false;
  bool refused_ = false;
  Interruption interruption_ = Interruption::kNone;
  std::string interruption_reason_;
  double interrupted_at_s_ = 0.0;

  void stop(Interruption why, std::string reason) {
    stopped_ = true;
    interruption_ = why;
    interruption_reason_ = std::move(reason);
    interrupted_at_s_ = sim_time_s;
  }
  std::array<std::string, plant::kMaxJoints> refusals_{};
  CalibrationObserver* observer_;  ///< null: no progress reports
  CalibrationProgress progress_;
  double next_report_s_ = 0.0;

  void note_refusal(int j, const char* what) {
    std::string& r = refusals_[static_cast<std::size_t>(j)];
    if (r.empty())
      r = std::string("the device refused to ") + what + " joint " + std::to_string(j + 1);
  }
  plant::SensorReading reading_;
  plant::MotorCommand command_;
  plant::JointVector torque_;
  plant::JointVector q_;
  plant::JointVector qd_;
  std::array<bool, plant::kMaxJoints> valid_{};
  std::vector<JointStats> stats_;
  std::array<double, plant::kMaxJoints> extra_cocontraction_a_{};
  std::array<double, plant::kMaxJoints> applied_cocontraction_a_{};
};

void prepare_segment(RecordedSegment& seg, int joints, const std::vector<int>& moving,
                     std::size_t capacity);

// Safety and fault checks shared by every moving phase; returns false to abort the phase. A joint
// faster than its description's velocity limit is braked here, at the sample it is seen, and
// moves no more in the cycle (stats' `stuck`, cause kVelocityLimit).
bool check_joint(const CalibrationModel& m, Io& io, int j, double error, double ref_velocity,
                 double dt);

JointSeries series_of(const RecordedSegment& seg, const CalibrationModel& m, std::size_t index,
                      double block_s);

struct MaskGuard {
  bool mask[plant::kMaxJoints] = {};  // every joint still
};

/// Whether `record` (when given) was prepared for the first joints of `moving`, in order.
inline bool record_matches(const RecordedSegment* record, const std::vector<int>& moving) {
  if (record == nullptr) return true;
  if (record->moving.size() > moving.size() || record->torque_n_m.size() != record->moving.size()) {
    return false;
  }
  return std::equal(record->moving.begin(), record->moving.end(), moving.begin());
}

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
  // The segment records the torque of the first `recorded` moving joints, those it was prepared
  // for (prepare_segment); a joint after them moves in the same run on a move that is not fitted.
  const std::size_t recorded = record != nullptr ? record->moving.size() : 0;
  GRAVITAS_DEMAND(record_matches(record, moving));
  bool first = true;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    io.read(g.mask);
    bool all_valid = true;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const int j = moving[i];
      const auto u = static_cast<std::size_t>(j);
      const ReferenceSample r = reference(i, t);
      const double kp = m.options.control.stiffness_fraction * m.max_torque_n_m[u];
      const double kd = kp / m.options.control.sliding_bandwidth_rad_per_s;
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
      for (std::size_t i = 0; i < recorded; ++i) {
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

/// Quintic move of joint j to `target` (scaled) under PD with the gravity feed-forward `poly` (a
/// zero polynomial: none). False when a safety check aborted it. The joint's statistics are the
/// caller's to keep or restore.
bool move_to(const CalibrationModel& m, Io& io, int j, double target, const Eigen::VectorXd& poly);

/// move_to() between phases: its samples do not count in the joint's statistics (they describe
/// the phases), which are as they were before the move.
bool move_between_phases(const CalibrationModel& m, Io& io, int j, double target,
                         const Eigen::VectorXd& poly);

/// The joints gravity loads (the others are reported unobservable and never moved).
std::vector<int> observable_joints(const CalibrationModel& m);

}  // namespace gravitas::estimator::procedure
