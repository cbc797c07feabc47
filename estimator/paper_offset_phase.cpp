#include "estimator/paper_offset_phase.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "estimator/composite_adaptive.hpp"
#include "estimator/gravity_polynomial.hpp"
#include "estimator/lag_filter.hpp"
#include "estimator/triangle_excitation.hpp"

namespace gravitas::estimator::procedure {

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
    io.unlock(j);
  }
  const double lambda = o.control.sliding_bandwidth_rad_per_s;
  const double eps = o.control.coulomb_velocity_scale;
  TriangleExcitation ex[2];
  for (int j = 0; j < 2; ++j) {
    ex[j].low = -o.excitation.range_fraction;
    ex[j].high = o.excitation.range_fraction;
    // Incommensurate periods, so the two joints' relative phase sweeps the whole cycle.
    constexpr double kPeriodStep = 0.29;
    ex[j].period_s = o.offset.period_s * (1.0 + kPeriodStep * j);
    ex[j].corner_blend_s = o.offset.corner_blend_s;
    ex[j].soft_start_s = o.offset.soft_start_s;
    ex[j].start = io.scaled(j);
  }
  constexpr int p = 9;
  CompositeAdaptiveModel law_model = o.control.law;
  law_model.initial_gain = o.offset.initial_gain;
  law_model.validate(p);
  CompositeAdaptiveData law;
  initialise(law_model, law, p);
  const LagFilterModel fm = LagFilterModel::make(o.control.regressor_filter_omega_rad_per_s,
                                                 o.control.regressor_filter_stages, dt);
  LagFilterData fd;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFilterChannels, 1> inputs(8);
  RegressorMatrix y = RegressorMatrix::Zero(2, p), w = RegressorMatrix::Zero(2, p);
  RowVector sigma(2), tau_f(2);
  MaskGuard g;
  g.mask[0] = g.mask[1] = true;
  const auto steps = static_cast<long>(std::llround(o.offset.phase_s / dt));
  const auto average_from =
      static_cast<long>(std::llround((o.offset.phase_s - 2.0 * o.offset.period_s) / dt));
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
      const double kp =
          o.control.stiffness_fraction * m.max_torque_n_m[static_cast<std::size_t>(j)];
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
    if (io.valid(0) && io.valid(1) && k > kAdaptiveStartSamples) {
      if (!update(law_model, law, y, sigma, w, tau_f) ||
          law.estimate.norm() > kDivergedEstimateNorm) {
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
        m, io, moving, o.control.move_s,
        [&](std::size_t i, double t) {
          return quintic_move(i == 0 ? from0 : from1, 0.0, o.control.move_s, t);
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
    io.lock_all();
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

}  // namespace gravitas::estimator::procedure
