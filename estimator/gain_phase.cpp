#include "estimator/gain_phase.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "estimator/composite_adaptive.hpp"
#include "estimator/gravity_polynomial.hpp"
#include "estimator/lag_filter.hpp"
#include "estimator/triangle_excitation.hpp"

namespace gravitas::estimator::procedure {

namespace {
// The online convergence test compares the gravity function at this many intervals of the
// excited range (nine points resolve a degree 4 polynomial's shape).
constexpr int kConvergenceGrid = 8;
}  // namespace

GainPhaseOutcome run_gain_phase(const CalibrationModel& m, CalibrationData& data, Io& io, int j,
                                double coulomb_n_m, CalibrationResult& result) {
  const CalibrationOptions& o = m.options;
  const int d = o.polynomial_degree;
  const int p = d + 3;
  const double dt = m.description.period_s;
  const auto u = static_cast<std::size_t>(j);
  const double kp = o.control.stiffness_fraction * m.max_torque_n_m[u];
  const double lambda = o.control.sliding_bandwidth_rad_per_s;
  const double kd = kp / lambda;
  const double eps = o.control.coulomb_velocity_scale;
  TriangleExcitation ex;
  ex.low = -o.excitation.range_fraction;
  ex.high = o.excitation.range_fraction;
  ex.period_s = o.gain.period_s;
  ex.corner_blend_s = o.excitation.corner_blend_s;
  ex.soft_start_s = o.gain.soft_start_s;
  ex.start = io.scaled(j);
  validate(ex);

  CompositeAdaptiveModel law_model = o.control.law;
  law_model.tracking_weight =
      std::min(o.control.law.tracking_weight, o.control.tracking_weight_per_damping * kd);
  CompositeAdaptiveData law;
  initialise(law_model, law, p);
  const LagFilterModel fm = LagFilterModel::make(o.control.regressor_filter_omega_rad_per_s,
                                                 o.control.regressor_filter_stages, dt);
  LagFilterData fd;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFilterChannels, 1> inputs(d + 2);
  RegressorMatrix y(1, p), w(1, p);
  RowVector sigma(1), tau_f(1);

  const auto steps = static_cast<long>(std::llround(o.gain.phase_s / dt));
  const auto period_steps = static_cast<long>(std::llround(o.gain.period_s / dt));
  const auto soft_steps = static_cast<long>(std::llround(o.gain.soft_start_s / dt));
  RecordedSegment& seg = data.sweeps[u];
  prepare_segment(seg, m.description.joint_count(), {j}, static_cast<std::size_t>(steps + 1));
  seg.first =
      static_cast<std::size_t>(std::llround(std::max(o.gain.soft_start_s, o.gain.fit_from_s) / dt));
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
    if (io.valid(j) && k > kAdaptiveStartSamples) {
      if (!update(law_model, law, y, sigma, w, tau_f) ||
          law.estimate.norm() > kDivergedEstimateNorm) {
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
    // Rows allocated before the phase only: no heap use in the loop, no row past the table.
    if (k % trace_every == 0 && data.trace_time.size() < data.trace_time.capacity() &&
        data.trace_time.size() < data.trace_values.size()) {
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
        for (int gi = 0; gi <= kConvergenceGrid; ++gi) {
          const double sg = -o.excitation.range_fraction +
                            2.0 * o.excitation.range_fraction * gi / kConvergenceGrid;
          double now = 0.0, before = 0.0, pw = 1.0;
          for (int i = 0; i <= d; ++i) {
            now += last_mean(2 + i) * pw;
            before += previous_mean(2 + i) * pw;
            pw *= sg;
          }
          change = std::max(change, std::abs(now - before));
          scale = std::max(scale, std::abs(now));
        }
        if (scale > 0.0 && change <= o.gain.convergence_tolerance * scale) {
          ++settled_periods;
          if (settled_periods >= o.gain.convergence_periods && std::isnan(out.converged_at_s)) {
            out.converged_at_s = t - o.gain.period_s * o.gain.convergence_periods;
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
  band *= o.gain.settle_band;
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

}  // namespace gravitas::estimator::procedure
