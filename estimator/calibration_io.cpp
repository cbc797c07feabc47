#include "estimator/calibration_io.hpp"

#include <cstdio>

#include "estimator/gravity_polynomial.hpp"

namespace gravitas::estimator::procedure {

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
  // The velocity limit (0: none stated). The brake stops the joint: withholding the drive torque
  // above the limit would also withhold gravity support, and the joint would fall through it.
  const double limit_v_per_s =
      m.description.joints[static_cast<std::size_t>(j)].velocity_limit_v_per_s;
  if (limit_v_per_s > 0.0 && io.valid(j) && std::abs(io.rate_v_per_s(j)) > limit_v_per_s) {
    s.stuck = true;
    s.abort_cause = FailureCause::kVelocityLimit;
    char text[200];
    std::snprintf(text, sizeof text,
                  "the joint moved at %.3f V/s, faster than its velocity limit of %.3f V/s: "
                  "braked at %.3f V",
                  io.rate_v_per_s(j), limit_v_per_s, io.volts(j));
    s.abort_reason = text;
    io.lock(j);
    return false;
  }
  // Where the reference was when the reading entered its band: a stiction hold during a slow
  // soft start also keeps the reading in its band, but the reference has hardly moved then.
  const double reference = io.scaled(j) - error;
  if (s.same_run <= 1) s.run_reference = reference;
  // Slower references (the soft start, the turning points) may rightly hold the reading still.
  constexpr double kStuckMinReferenceSpeed = 0.05;  // scaled units per second
  if (std::abs(ref_velocity) > kStuckMinReferenceSpeed &&
      s.same_run >= static_cast<long>(m.options.self_test.stuck_samples) &&
      std::abs(reference - s.run_reference) >= m.options.self_test.stuck_travel_scaled) {
    s.stuck = true;
    const double at = io.scaled(j);
    const double half_range_v = m.scaling[static_cast<std::size_t>(j)].half_range_v;
    // A dead channel reads wherever it died and never moved; a joint that moved and then stopped
    // following (pinned on an end stop, or hanging where a tendon that cannot pull leaves it)
    // read other values first.
    const bool moved_before = std::abs(s.run_anchor_v - s.first_v) >=
                              m.options.self_test.stall_travel_scaled * half_range_v;
    char text[320];
    s.abort_cause = std::abs(at) >= m.options.self_test.end_stop_scaled || moved_before
                        ? FailureCause::kEndStop
                        : FailureCause::kSensorStuck;
    if (std::abs(at) >= m.options.self_test.end_stop_scaled) {
      // A joint pinned on its end stop reads its limit; a dead channel reads wherever it died.
      std::snprintf(text, sizeof text,
                    "the joint stayed at its %s end stop (%.3f V) for %ld samples while commanded "
                    "to move away: a tendon does not pull or the motor does not drive",
                    at > 0.0 ? "upper" : "lower", io.volts(j), s.same_run);
    } else if (moved_before) {
      std::snprintf(text, sizeof text,
                    "the joint stopped following at %.3f V (%.2f of the half range) for %ld "
                    "samples while commanded to move, after moving there from %.3f V: a tendon "
                    "does not pull or the motor does not drive",
                    io.volts(j), at, s.same_run, s.first_v);
    } else {
      std::snprintf(text, sizeof text,
                    "the position sensor is stuck: its reading stayed within %.3f V of %.3f V for "
                    "%ld samples while the joint was commanded to move",
                    m.options.self_test.stuck_band_v, io.volts(j), s.same_run);
    }
    s.abort_reason = text;
    return false;
  }
  if (std::abs(error) > m.options.self_test.max_tracking_error) {
    s.error_time_s += dt;
  } else {
    s.error_time_s = 0.0;
  }
  if (s.error_time_s > m.options.self_test.divergence_s) {
    s.diverged = true;
    s.abort_cause = FailureCause::kTrackingDiverged;
    s.abort_reason =
        "the tracking error exceeded " + std::to_string(m.options.self_test.max_tracking_error) +
        " of the half range for " + std::to_string(m.options.self_test.divergence_s) + " s";
    return false;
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

bool move_to(const CalibrationModel& m, Io& io, int j, double target, const Eigen::VectorXd& poly) {
  const double from = io.scaled(j);
  const double duration_s = m.options.control.move_s;
  return run_pd(
      m, io, {j}, duration_s,
      [&](std::size_t, double t) { return quintic_move(from, target, duration_s, t); },
      [&](std::size_t, double, const ReferenceSample& r) {
        return evaluate_polynomial(poly, r.position);
      },
      nullptr);
}

bool move_between_phases(const CalibrationModel& m, Io& io, int j, double target,
                         const Eigen::VectorXd& poly) {
  const JointStats saved = io.stats(j);
  const bool moved = move_to(m, io, j, target, poly);
  io.stats(j) = saved;
  return moved;
}

std::vector<int> observable_joints(const CalibrationModel& m) {
  std::vector<int> v;
  for (int j = 0; j < m.description.joint_count(); ++j) {
    if (m.unobservable_reason[static_cast<std::size_t>(j)].empty()) v.push_back(j);
  }
  return v;
}

}  // namespace gravitas::estimator::procedure
