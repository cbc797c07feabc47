#include "estimator/offset_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

// Fewer usable rows than this per parameter leave the block covariance without support.
constexpr int kMinRowsPerParameter = 10;
// A Gauss-Newton step in an offset is clamped to this (17 deg): the linearisation of the
// cosines is poor beyond it and the next iteration continues from there.
constexpr double kMaxStepRad = 0.3;
// See the convergence test in fit_offsets().
constexpr double kStepToleranceRad = 1e-5;
// A Gauss-Newton step in a torque scale is clamped to this (the tolerance is a few percent).
constexpr double kMaxScaleStep = 0.1;

struct Row {
  int segment = 0;
  int moving_index = 0;
  int joint = 0;
  std::size_t sample = 0;
  int block = 0;
};

struct Prepared {
  // Per segment: smoothed positions (volts) of all joints, smoothed torque, derivatives (scaled).
  std::vector<std::vector<std::vector<double>>> q;
  std::vector<std::vector<std::vector<double>>> tau, yd, ydd;
  std::vector<Row> rows;
  int blocks = 0;
  int nuisance_columns = 0;
  std::vector<int> nuisance_offset;  // first nuisance column of (segment, moving index)
};

Prepared prepare(const OffsetFitInput& in, const std::vector<const RecordedSegment*>& segs,
                 const BatchOptions& o) {
  Prepared p;
  const int n = in.chain->joints;
  const auto block_len = static_cast<std::size_t>(std::max(1.0, in.block_s / in.dt_s));
  const auto edge = static_cast<std::size_t>(o.edge_s / in.dt_s);
  const auto step = static_cast<std::size_t>(std::max(1, o.decimation));
  for (std::size_t sidx = 0; sidx < segs.size(); ++sidx) {
    const RecordedSegment& seg = *segs[sidx];
    auto& qs = p.q.emplace_back(static_cast<std::size_t>(n));
    auto& ts = p.tau.emplace_back(seg.moving.size());
    auto& vs = p.yd.emplace_back(seg.moving.size());
    auto& as = p.ydd.emplace_back(seg.moving.size());
    for (int j = 0; j < n; ++j) {
      smooth_zero_phase(seg.position_v[static_cast<std::size_t>(j)], o.smoothing_omega_rad_per_s,
                        o.smoothing_stages, in.dt_s, qs[static_cast<std::size_t>(j)]);
    }
    for (std::size_t m = 0; m < seg.moving.size(); ++m) {
      smooth_zero_phase(seg.torque_n_m[m], o.smoothing_omega_rad_per_s, o.smoothing_stages, in.dt_s,
                        ts[m]);
      const auto j = static_cast<std::size_t>(seg.moving[m]);
      std::vector<double> scaled(qs[j].size());
      for (std::size_t i = 0; i < scaled.size(); ++i) scaled[i] = in.scaling[j].to_scaled(qs[j][i]);
      differentiate(scaled, in.dt_s, vs[m], as[m]);
      p.nuisance_offset.push_back(p.nuisance_columns);
      p.nuisance_columns += 3;
    }
    const std::size_t len = seg.position_v.empty() ? 0 : seg.position_v[0].size();
    const std::size_t begin = std::max(seg.first, edge);
    const std::size_t end = len > edge ? len - edge : 0;
    const auto reach = static_cast<std::size_t>(kSmoothingReachTimeConstants * o.smoothing_stages /
                                                o.smoothing_omega_rad_per_s / in.dt_s);
    std::size_t last_bad = static_cast<std::size_t>(-1);
    std::vector<std::size_t> next_bad(len, static_cast<std::size_t>(-1));
    std::size_t nb = static_cast<std::size_t>(-1);
    for (std::size_t i = len; i-- > 0;) {
      if (!seg.valid.empty() && seg.valid[i] == 0) nb = i;
      next_bad[i] = nb;
    }
    // Corner samples (slow) carry the drive dynamics the model lacks: keep the fast ones.
    std::vector<double> min_speed(seg.moving.size(), 0.0);
    for (std::size_t m = 0; m < seg.moving.size() && begin < end; ++m) {
      std::vector<std::size_t> candidates;
      for (std::size_t i = begin; i < end; i += step) candidates.push_back(i);
      const std::vector<std::size_t> fast = fast_rows(candidates, vs[m], o.min_speed_fraction);
      double lowest = std::numeric_limits<double>::infinity();
      for (std::size_t i : fast) lowest = std::min(lowest, std::abs(vs[m][i]));
      min_speed[m] = fast.size() == candidates.size() ? 0.0 : lowest;
    }
    int max_block = -1;
    for (std::size_t i = 0; i < end; ++i) {
      if (!seg.valid.empty() && seg.valid[i] == 0) last_bad = i;
      if (i < begin || (i - begin) % step != 0) continue;
      if ((last_bad != static_cast<std::size_t>(-1) && i - last_bad <= reach) ||
          (next_bad[i] != static_cast<std::size_t>(-1) && next_bad[i] - i <= reach)) {
        continue;
      }
      bool slow = false;
      for (std::size_t m = 0; m < seg.moving.size(); ++m) {
        slow = slow || std::abs(vs[m][i]) < min_speed[m];
      }
      if (slow) continue;
      const int block = p.blocks + static_cast<int>((i - begin) / block_len);
      max_block = std::max(max_block, block);
      for (std::size_t m = 0; m < seg.moving.size(); ++m) {
        p.rows.push_back(Row{static_cast<int>(sidx), static_cast<int>(m), seg.moving[m], i, block});
      }
    }
    p.blocks = max_block + 1 > p.blocks ? max_block + 1 : p.blocks;
  }
  return p;
}

}  // namespace

OffsetFit fit_offsets(const OffsetFitInput& in, const std::vector<const RecordedSegment*>& segs,
                      const BatchOptions& o, int max_iterations) {
  OffsetFit fit;
  const ChainModel& chain = *in.chain;
  const int n = chain.joints;
  const Prepared p = prepare(in, segs, o);
  std::vector<int> free;
  for (int j = 0; j < n; ++j) {
    if (in.estimate_offset[static_cast<std::size_t>(j)]) free.push_back(j);
  }
  const int nf = static_cast<int>(free.size());
  std::vector<int> scaled;
  for (int j = 0; j < n && !in.estimate_scale.empty(); ++j) {
    if (in.estimate_scale[static_cast<std::size_t>(j)]) scaled.push_back(j);
  }
  const int ns = static_cast<int>(scaled.size());
  // Column of each joint's scale among the Gauss-Newton columns (-1: fixed).
  std::vector<int> scale_column(static_cast<std::size_t>(n), -1);
  const int ng = chain.terms;
  const int nn = p.nuisance_columns;
  for (int k = 0; k < ns; ++k) {
    scale_column[static_cast<std::size_t>(scaled[static_cast<std::size_t>(k)])] = ng + nn + nf + k;
  }
  std::vector<double> torque_scale(static_cast<std::size_t>(n), 1.0);
  if (in.initial_torque_scale.size() == static_cast<std::size_t>(n)) {
    torque_scale = in.initial_torque_scale;
  }
  if (p.rows.size() < static_cast<std::size_t>(kMinRowsPerParameter * (ng + nn + nf + ns)) ||
      p.blocks < 2) {
    fit.reason = "too few usable samples for the offset fit";
    return fit;
  }
  std::vector<double> beta_rad(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    beta_rad[static_cast<std::size_t>(j)] =
        in.initial_offset_deg[static_cast<std::size_t>(j)] * kRadPerDeg;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ng);
  const int cols_with_beta = ng + nn + nf + ns;
  const double scale_v = o.coulomb_velocity_scale;
  // Per row, at the current offsets: the moving joint's regressor row (ng values) and its
  // derivative by each free offset (nf x ng), signed by the gain. Evaluated once per distinct set
  // of offsets: the first two solves share theirs, and so do the three passes at the solution.
  const std::size_t stride = static_cast<std::size_t>(ng) * static_cast<std::size_t>(1 + nf);
  std::vector<double> cache(p.rows.size() * stride);
  std::vector<int> nuisance(p.rows.size());
  {
    std::vector<int> moving_before(segs.size(), 0);
    for (std::size_t si = 1; si < segs.size(); ++si) {
      moving_before[si] = moving_before[si - 1] + static_cast<int>(segs[si - 1]->moving.size());
    }
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      const Row& row = p.rows[r];
      nuisance[r] =
          ng + 3 * (moving_before[static_cast<std::size_t>(row.segment)] + row.moving_index);
    }
  }
  auto evaluate_rows = [&]() {
    ChainData cd;
    GravityRegressor a;
    std::vector<GravityRegressor> da(static_cast<std::size_t>(nf));
    Eigen::VectorXd theta(n);
    int cached_segment = -1;
    std::size_t cached_sample = static_cast<std::size_t>(-1);
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      const Row& row = p.rows[r];
      const auto s = static_cast<std::size_t>(row.segment);
      // Rows of the joints moving together in one sample share its chain evaluation.
      if (row.segment != cached_segment || row.sample != cached_sample) {
        for (int j = 0; j < n; ++j) {
          const auto uj = static_cast<std::size_t>(j);
          theta(j) = in.gain_deg_per_v[uj] * kRadPerDeg * p.q[s][uj][row.sample] + beta_rad[uj];
        }
        forward_kinematics(chain, cd, theta);
        gravity_regressor(chain, cd, a);
        for (int f = 0; f < nf; ++f) {
          gravity_regressor_derivative(chain, cd, free[static_cast<std::size_t>(f)],
                                       da[static_cast<std::size_t>(f)]);
        }
        cached_segment = row.segment;
        cached_sample = row.sample;
      }
      const auto uj = static_cast<std::size_t>(row.joint);
      const double sign = in.gain_deg_per_v[uj] >= 0.0 ? 1.0 : -1.0;
      double* out = cache.data() + r * stride;
      for (int c = 0; c < ng; ++c) out[c] = sign * a(row.joint, c);
      for (int f = 0; f < nf; ++f) {
        for (int c = 0; c < ng; ++c) {
          out[ng * (1 + f) + c] = sign * da[static_cast<std::size_t>(f)](row.joint, c);
        }
      }
    }
  };
  Eigen::VectorXd col;
  LinearFit last;
  // Normal equations of one Gauss-Newton step at the offsets of the last evaluate_rows();
  // `direction` keeps only the rows whose moving joint sweeps up (+1) or down (-1), 0 keeps all.
  // `with_scale`: the torque scales' columns too (else they stay at their current values).
  auto build = [&](bool with_beta, int direction, bool with_scale) {
    with_scale = with_scale && with_beta;
    const int cols = with_scale ? cols_with_beta : with_beta ? ng + nn + nf : ng + nn;
    NormalEquations ne(cols, p.blocks);
    col.resize(cols);
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      const Row& row = p.rows[r];
      const auto s = static_cast<std::size_t>(row.segment);
      const auto m = static_cast<std::size_t>(row.moving_index);
      if (direction * p.yd[s][m][row.sample] < 0.0) continue;
      const double* cached = cache.data() + r * stride;
      const auto uj = static_cast<std::size_t>(row.joint);
      const double sj = torque_scale[uj];
      col.setZero();
      for (int c = 0; c < ng; ++c) col(c) = sj * cached[c];
      const int nuis = nuisance[r];
      col(nuis) = p.ydd[s][m][row.sample];
      col(nuis + 1) = p.yd[s][m][row.sample];
      col(nuis + 2) = std::tanh(p.yd[s][m][row.sample] / scale_v);
      if (with_beta) {
        for (int f = 0; f < nf; ++f) {
          double d = 0.0;
          for (int c = 0; c < ng; ++c) d += cached[ng * (1 + f) + c] * x(c);
          col(ng + nn + f) = sj * d;
        }
        if (with_scale && scale_column[uj] >= 0) {
          double g = 0.0;
          for (int c = 0; c < ng; ++c) g += cached[c] * x(c);
          col(scale_column[uj]) = g;
        }
      }
      // A row weight w multiplies the row's residual: w^2 in the normal equations.
      const double w = in.joint_weight.empty() ? 1.0 : in.joint_weight[uj];
      ne.add(col, p.tau[s][m][row.sample], row.block, w * w);
    }
    return ne;
  };
  evaluate_rows();
  for (int iter = 0; iter <= max_iterations; ++iter) {
    const bool with_beta = iter > 0;
    last = build(with_beta, 0, true).solve();
    if (!last.ok) {
      fit.reason = "the offset least-squares problem is singular";
      return fit;
    }
    x = last.parameters.head(ng);
    fit.iterations = iter;
    if (!with_beta) continue;
    double max_step = 0.0;
    for (int f = 0; f < nf; ++f) {
      const double step = std::clamp(last.parameters(ng + nn + f), -kMaxStepRad, kMaxStepRad);
      beta_rad[static_cast<std::size_t>(free[static_cast<std::size_t>(f)])] += step;
      max_step = std::max(max_step, std::abs(step));
    }
    for (int k = 0; k < ns; ++k) {
      const auto j = static_cast<std::size_t>(scaled[static_cast<std::size_t>(k)]);
      const double step =
          std::clamp(last.parameters(scale_column[j]), -kMaxScaleStep, kMaxScaleStep);
      torque_scale[j] += step;
      max_step = std::max(max_step, std::abs(step));
    }
    evaluate_rows();
    // Gauss-Newton converges quadratically here (steps of 0.085, 1e-3, 4e-6 rad from the cosine
    // phases on two-link): after a step below 1e-5 rad (0.0006 deg, a tenth of the offsets' own
    // spread) what is left is of the order of its square.
    if (max_step < kStepToleranceRad) break;
  }
  // The last solve holds the covariance of the final step, i.e. of the offsets. With torque
  // scales free it is taken with the scales held at the solution: the block covariance put the
  // two-link scale's standard error at 0.4-0.5 %, ten times its scatter over units (0.03 %,
  // manufactured seeds 101-300), and that made the offsets' intervals 8-20 times their RMS error.
  // The scale's own standard error is reported beside it.
  LinearFit scale_free = last;
  if (ns > 0) {
    const LinearFit conditional = build(true, 0, false).solve();
    if (conditional.ok) last = conditional;
  }
  fit.ok = true;
  fit.blocks = last.blocks;
  fit.offset_deg.assign(static_cast<std::size_t>(n), 0.0);
  fit.offset_sd_deg.assign(static_cast<std::size_t>(n), 0.0);
  fit.offset_identifiable.assign(static_cast<std::size_t>(n), false);
  for (int j = 0; j < n; ++j) {
    double b = std::remainder(beta_rad[static_cast<std::size_t>(j)], 2.0 * std::numbers::pi);
    fit.offset_deg[static_cast<std::size_t>(j)] = b / kRadPerDeg;
  }
  for (int f = 0; f < nf; ++f) {
    const int c = ng + nn + f;
    const auto j = static_cast<std::size_t>(free[static_cast<std::size_t>(f)]);
    fit.offset_sd_deg[j] = std::sqrt(std::max(0.0, last.covariance(c, c))) / kRadPerDeg;
    fit.offset_identifiable[j] = std::find(last.unidentifiable.begin(), last.unidentifiable.end(),
                                           c) == last.unidentifiable.end();
  }
  // Model error seen in the data: the same fit on the up-sweeps alone and on the down-sweeps
  // alone (one Gauss-Newton step from the joint solution). Friction or drive dynamics the model
  // lacks act differently in the two directions and pull the two apart.
  fit.offset_split_deg.assign(static_cast<std::size_t>(n), 0.0);
  // Their mean cancels model error that acts oppositely in the two directions; the joint fit,
  // weighting the directions by their unequal time and information, keeps a share of it.
  fit.offset_balance_shift_deg.assign(static_cast<std::size_t>(n),
                                      std::numeric_limits<double>::quiet_NaN());
  {
    // Each direction alone hardly separates a torque scale: the scales stay at the solution.
    const LinearFit up = build(true, 1, false).solve();
    const LinearFit down = build(true, -1, false).solve();
    const auto separates = [](const LinearFit& f, int c) {
      return std::find(f.unidentifiable.begin(), f.unidentifiable.end(), c) ==
             f.unidentifiable.end();
    };
    if (up.ok && down.ok) {
      for (int f = 0; f < nf; ++f) {
        const int c = ng + nn + f;
        const auto j = static_cast<std::size_t>(free[static_cast<std::size_t>(f)]);
        fit.offset_split_deg[j] = (up.parameters(c) - down.parameters(c)) / kRadPerDeg;
        if (separates(up, c) && separates(down, c)) {
          fit.offset_balance_shift_deg[j] =
              -0.5 * (up.parameters(c) + down.parameters(c)) / kRadPerDeg;
        }
      }
    }
  }
  fit.first_moment_kg_m.assign(x.data(), x.data() + x.size());
  fit.torque_scale = torque_scale;
  fit.torque_scale_sd.assign(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < ns; ++k) {
    const auto j = static_cast<std::size_t>(scaled[static_cast<std::size_t>(k)]);
    fit.torque_scale_sd[j] =
        std::sqrt(std::max(0.0, scale_free.covariance(scale_column[j], scale_column[j])));
  }
  // Residual RMS per joint at the solution.
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  std::vector<long> cnt(static_cast<std::size_t>(n), 0);
  {
    const Eigen::VectorXd& prm = last.parameters;
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      const Row& row = p.rows[r];
      const auto s = static_cast<std::size_t>(row.segment);
      const auto uj = static_cast<std::size_t>(row.joint);
      const auto m = static_cast<std::size_t>(row.moving_index);
      const double* cached = cache.data() + r * stride;
      double gravity = 0.0;
      for (int c = 0; c < ng; ++c) gravity += cached[c] * x(c);
      gravity *= torque_scale[uj];
      const int nuis = nuisance[r];
      const double model = gravity + prm(nuis) * p.ydd[s][m][row.sample] +
                           prm(nuis + 1) * p.yd[s][m][row.sample] +
                           prm(nuis + 2) * std::tanh(p.yd[s][m][row.sample] / scale_v);
      const double e = p.tau[s][m][row.sample] - model;
      sum[uj] += e * e;
      ++cnt[uj];
    }
  }
  fit.residual_rms_n_m.assign(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    fit.residual_rms_n_m[uj] =
        cnt[uj] > 0 ? std::sqrt(sum[uj] / static_cast<double>(cnt[uj])) : 0.0;
  }
  return fit;
}

}  // namespace gravitas::estimator
