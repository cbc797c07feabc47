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
// Time since the phase began from which every traced polynomial coefficient stays within
// band_fraction of the largest coefficient of `estimate` around it; NaN if the last one is
// outside.
double settling_time_s(const CalibrationData& data, std::size_t trace_base,
                       const Eigen::Ref<const Eigen::VectorXd>& estimate, int poly0, int p,
                       double band_fraction) {
  double band = 0.0;
  for (int i = poly0; i < p; ++i) band = std::max(band, std::abs(estimate(i)));
  band *= band_fraction;
  double settled = kNan;
  for (std::size_t ti = data.trace_time.size(); ti-- > trace_base;) {
    for (int i = poly0; i < p; ++i) {
      if (std::abs(data.trace_values[ti][static_cast<std::size_t>(i)] - estimate(i)) > band) {
        return settled;
      }
    }
    settled = data.trace_time[ti];
  }
  return settled;
}

}  // namespace

GainPhaseOutcome run_gain_phase(const CalibrationModel& m, CalibrationData& data, Io& io, int j,
                                double coulomb_n_m, CalibrationResult& result) {
  const CalibrationOptions& o = m.options;
  const int d = o.polynomial_degree;
  // Without a friction phase the law adapts the Coulomb level itself (a regressor column
  // tanh(s_dot_r / eps) before the polynomial).
  const int nc = o.friction.periods == 0 ? 1 : 0;
  const int poly0 = 2 + nc;
  const int p = d + 3 + nc;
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
  law_model.forgetting_rate_per_s = o.gain.forgetting_rate_per_s;
  law_model.tracking_weight =
      std::min(o.control.law.tracking_weight, o.control.tracking_weight_per_damping * kd);
  CompositeAdaptiveData law;
  initialise(law_model, law, p);
  const LagFilterModel fm = LagFilterModel::make(o.control.regressor_filter_omega_rad_per_s,
                                                 o.control.regressor_filter_stages, dt);
  LagFilterData fd;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFilterChannels, 1> inputs(d + 2 +
                                                                                          nc);
  RegressorMatrix y(1, p), w(1, p);
  RowVector sigma(1), tau_f(1);

  const auto steps = static_cast<long>(std::llround(o.gain.phase_s / dt));
  const auto half_steps = static_cast<long>(std::llround(0.5 * o.gain.period_s / dt));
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
  ParameterVector half_sum = ParameterVector::Zero(p);
  ParameterVector previous_half = ParameterVector::Zero(p);
  ParameterVector second_half = ParameterVector::Zero(p);
  ParameterVector last_mean = ParameterVector::Zero(p);
  bool have_previous = false;
  int settled_checks = 0;
  double prediction_sq_sum = 0.0;
  long prediction_count = 0;
  double prev_tau = 0.0;
  GainPhaseOutcome out;
  out.visited_min = std::numeric_limits<double>::infinity();
  out.visited_max = -std::numeric_limits<double>::infinity();
  const double phase_start = io.sim_time_s;
  const double fit_length_s = o.gain.min_phase_s - std::max(o.gain.soft_start_s, o.gain.fit_from_s);
  long k = 0;
  bool stop_early = false;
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
    if (nc == 1) y(0, 2) = std::tanh(sdr / eps);
    double power = 1.0;
    for (int i = 0; i <= d; ++i) {
      y(0, poly0 + i) = power;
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
    if (nc == 1) inputs(d + 2) = std::tanh(sd / eps);
    step(fm, fd, inputs);
    w(0, 0) = output_acceleration(fm, fd, 0, s);
    w(0, 1) = output_rate(fm, fd, 0, s);
    if (nc == 1) w(0, 2) = output(fm, fd, d + 2);
    w(0, poly0) = 1.0;
    for (int i = 1; i <= d; ++i) w(0, poly0 + i) = output(fm, fd, i);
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
    // Online convergence, every half period: the mean estimate over the last whole period
    // against the mean over the whole period half a period earlier (both windows hold one up and
    // one down sweep), compared as gravity functions on a grid.
    half_sum += law.estimate;
    if (k >= soft_steps && (k - soft_steps + 1) % half_steps == 0) {
      const long halves = (k - soft_steps + 1) / half_steps;
      const bool whole_period = halves % 2 == 0;
      if (halves >= 2) {
        last_mean = (half_sum + previous_half) / static_cast<double>(2 * half_steps);
      }
      if (halves >= 3) {
        const ParameterVector before_mean =
            (previous_half + second_half) / static_cast<double>(2 * half_steps);
        double change = 0.0, scale = 0.0;
        for (int gi = 0; gi <= kConvergenceGrid; ++gi) {
          const double sg = -o.excitation.range_fraction +
                            2.0 * o.excitation.range_fraction * gi / kConvergenceGrid;
          double now = 0.0, before = 0.0, pw = 1.0;
          for (int i = 0; i <= d; ++i) {
            now += last_mean(poly0 + i) * pw;
            before += before_mean(poly0 + i) * pw;
            pw *= sg;
          }
          change = std::max(change, std::abs(now - before));
          scale = std::max(scale, std::abs(now));
        }
        if (scale > 0.0 && change <= o.gain.convergence_tolerance * scale) {
          ++settled_checks;
          if (settled_checks >= o.gain.convergence_periods && std::isnan(out.converged_at_s)) {
            out.converged_at_s = t - 0.5 * o.gain.period_s * o.gain.convergence_periods;
          }
        } else {
          settled_checks = 0;
          out.converged_at_s = kNan;
        }
      }
      have_previous = halves >= 2;
      second_half = previous_half;
      previous_half = half_sum;
      half_sum.setZero();
      // The phase ends on a whole period (the sweeps then cover the range evenly) once settled,
      // and once the coefficients have stayed near the period's mean for the whole fit window
      // (a joint whose estimates creep, six-dof's joint 5, runs on: fitted from 3.5 s its gain
      // error reached -0.08 %).
      if (whole_period && !std::isnan(out.converged_at_s) &&
          t + dt >= o.gain.min_phase_s - 0.5 * dt &&
          settling_time_s(data, trace_base, last_mean.head(p), poly0, p, o.gain.fit_settle_band) <=
              t - fit_length_s) {
        io.sim_time_s += dt;
        ++k;
        stop_early = true;
        break;
      }
    } else if (k < soft_steps) {
      half_sum.setZero();
    }
    io.sim_time_s += dt;
  }
  out.completed = k == steps || stop_early;
  // A run that settled later than the shortest one is fitted over the same length at its end:
  // its earlier samples still carry the slower transient.
  const auto fit_steps = static_cast<long>(std::llround(fit_length_s / dt));
  if (k - fit_steps > static_cast<long>(seg.first))
    seg.first = static_cast<std::size_t>(k - fit_steps);
  out.final_estimate = Eigen::VectorXd(last_mean.head(p));
  if (!have_previous) out.final_estimate = Eigen::VectorXd(law.estimate.head(p));
  if (prediction_count > 0) {
    out.prediction_rms_n_m = std::sqrt(prediction_sq_sum / static_cast<double>(prediction_count));
  }
  // Retrospective settling time of the polynomial coefficients (the paper's Figure 1 reading).
  const double settled =
      settling_time_s(data, trace_base, out.final_estimate, poly0, p, o.gain.settle_band);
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
