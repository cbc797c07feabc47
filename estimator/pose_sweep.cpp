#include "estimator/pose_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "estimator/gravity_polynomial.hpp"
#include "estimator/triangle_excitation.hpp"

namespace gravitas::estimator::procedure {

namespace {
// The largest standard error of the fitted torque scale that is kept: below the spread of the
// torque constant's own tolerance (+/-5 %, a standard deviation of 2.9 %), so the fitted scale
// is better than the datasheet's. Measured (block covariance, conservative: the scale's scatter
// over units is a tenth of it): two-link 0.4-0.53 %, six-dof's elbow 0.16 %.
constexpr double kMaxScaleSd = 0.02;
}  // namespace

bool run_pose_sweep(const CalibrationModel& m, CalibrationData& data, Io& io, int first, int next,
                    double pose_scaled, const Eigen::VectorXd& first_poly,
                    const Eigen::VectorXd& next_poly, const DriveTerms& drive, int step,
                    int steps) {
  const PoseSweepOptions& o = m.options.pose_sweep;
  const CalibrationOptions& co = m.options;
  const int n = m.description.joint_count();
  const double dt = m.description.period_s;
  if (io.stopped()) return false;
  io.set_phase(first + 1, "offset", step, steps);
  io.unlock(next);
  io.unlock(first);
  TriangleExcitation ex;
  ex.low = -co.excitation.range_fraction;
  ex.high = co.excitation.range_fraction;
  ex.period_s = o.period_s;
  ex.corner_blend_s = co.excitation.corner_blend_s;
  // The second joint moves to its pose while the first soft-starts: one move's time saved.
  const double soft_start_s = std::max(o.soft_start_s, co.control.move_s);
  ex.soft_start_s = soft_start_s;
  ex.start = io.scaled(first);
  // The wave reaches its upper turning point as the soft start ends, and the recording runs
  // whole periods from there plus the fit's trimmed edge: every up-sweep has its down-sweep over
  // the same angles, so model error that acts oppositely in the two directions cancels instead of
  // tilting the sinusoid.
  ex.phase = std::fmod(1.25 - soft_start_s / o.period_s, 1.0);
  if (ex.phase < 0.0) ex.phase += 1.0;
  const double eps = co.batch.fit.coulomb_velocity_scale;
  // Without the friction and inertia fed forward the PD lags and sticks at low speed, and that
  // sweep's offsets moved by up to 0.1 deg with its period (two-link, seeds 101-160).
  const auto sweep_feed_forward = [&](const ReferenceSample& r) {
    const double gravity =
        first_poly.size() > 0 ? evaluate_polynomial(first_poly, r.position) : 0.0;
    return gravity + drive.inertia_n_m_s2 * r.acceleration + drive.viscous_n_m_s * r.velocity +
           drive.coulomb_n_m * std::tanh(r.velocity / eps);
  };
  // One segment from the start of the soft start, fitted from its end (seg.first): the fit's
  // trimmed edge then falls inside the soft start, as it did when the move came first.
  const double duration_s = o.periods * o.period_s + co.batch.fit.edge_s;
  RecordedSegment& seg = data.pose_sweep;
  prepare_segment(seg, n, {first}, static_cast<std::size_t>((soft_start_s + duration_s) / dt) + 4);
  seg.first = static_cast<std::size_t>(std::llround(soft_start_s / dt));
  const double next_from = io.scaled(next);
  const JointStats next_saved = io.stats(next);  // its move's samples do not count
  const bool started = run_pd(
      m, io, {first, next}, soft_start_s,
      [&](std::size_t i, double t) {
        return i == 0 ? evaluate(ex, t) : quintic_move(next_from, pose_scaled, soft_start_s, t);
      },
      [&](std::size_t i, double, const ReferenceSample& r) {
        return i == 0 ? sweep_feed_forward(r) : evaluate_polynomial(next_poly, r.position);
      },
      &seg);  // the first joint's torque only: the segment records one moving joint
  io.stats(next) = next_saved;
  io.lock(next);
  if (!started || io.stopped()) {
    io.lock(first);
    return false;
  }

  const bool ok = run_pd(
      m, io, {first}, duration_s,
      [&](std::size_t, double t) { return evaluate(ex, soft_start_s + t); },
      [&](std::size_t, double, const ReferenceSample& r) { return sweep_feed_forward(r); }, &seg);
  io.lock(first);
  io.set_phase(0, "offset", step, steps);  // the fit, every joint locked
  return ok && !io.stopped();
}

OffsetFit fit_with_pose_sweep(const CalibrationModel& m, CalibrationData& data, Io& io,
                              OffsetFitInput& fin, std::vector<const RecordedSegment*>& segments,
                              const OffsetFit& first_fit, int first, int next,
                              const Eigen::VectorXd& first_poly, const Eigen::VectorXd& next_poly,
                              const DriveTerms& drive, int step, int steps) {
  // Without a first solution there is nothing to separate, and no start for the fit.
  if (!first_fit.ok) return first_fit;
  if (!run_pose_sweep(m, data, io, first, next, m.options.pose_sweep.distal_pose_scaled, first_poly,
                      next_poly, drive, step, steps)) {
    return first_fit;
  }
  std::vector<const RecordedSegment*> with_pose = segments;
  with_pose.push_back(&data.pose_sweep);
  OffsetFitInput scaled = fin;
  scaled.initial_offset_deg = first_fit.offset_deg;  // fewer Gauss-Newton steps from there
  scaled.estimate_scale.assign(static_cast<std::size_t>(m.chain.joints), false);
  scaled.estimate_scale[static_cast<std::size_t>(next)] = true;
  OffsetFit fit = fit_offsets(scaled, with_pose, m.options.batch.fit);
  const auto un = static_cast<std::size_t>(next);
  if (!fit.ok || !(fit.torque_scale_sd[un] <= kMaxScaleSd)) return first_fit;
  fin = std::move(scaled);
  segments = std::move(with_pose);
  return fit;
}

}  // namespace gravitas::estimator::procedure
