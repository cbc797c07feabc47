#include "estimator/offset_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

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
    const auto reach =
        static_cast<std::size_t>(4.0 * o.smoothing_stages / o.smoothing_omega_rad_per_s / in.dt_s);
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
  const int ng = chain.terms;
  const int nn = p.nuisance_columns;
  if (p.rows.size() < static_cast<std::size_t>(10 * (ng + nn + nf)) || p.blocks < 2) {
    fit.reason = "too few usable samples for the offset fit";
    return fit;
  }
  std::vector<double> beta_rad(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    beta_rad[static_cast<std::size_t>(j)] =
        in.initial_offset_deg[static_cast<std::size_t>(j)] * kRad;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ng);
  ChainData cd;
  GravityRegressor a;
  std::vector<GravityRegressor> da(static_cast<std::size_t>(nf));
  Eigen::VectorXd theta(n);
  Eigen::VectorXd col;
  LinearFit last;
  const int cols_with_beta = ng + nn + nf;
  const double scale_v = o.coulomb_velocity_scale;
  // Normal equations of one Gauss-Newton step at the current offsets; `direction` keeps only the
  // rows whose moving joint sweeps up (+1) or down (-1), 0 keeps all.
  auto build = [&](bool with_beta, int direction) {
    const int cols = with_beta ? cols_with_beta : ng + nn;
    NormalEquations ne(cols, p.blocks);
    col.resize(cols);
    int cached_segment = -1;
    std::size_t cached_sample = static_cast<std::size_t>(-1);
    for (const Row& r : p.rows) {
      const auto s = static_cast<std::size_t>(r.segment);
      if (r.segment != cached_segment || r.sample != cached_sample) {
        for (int j = 0; j < n; ++j) {
          const auto uj = static_cast<std::size_t>(j);
          theta(j) = in.gain_deg_per_v[uj] * kRad * p.q[s][uj][r.sample] + beta_rad[uj];
        }
        forward_kinematics(chain, cd, theta);
        gravity_regressor(chain, cd, a);
        if (with_beta) {
          for (int f = 0; f < nf; ++f) {
            gravity_regressor_derivative(chain, cd, free[static_cast<std::size_t>(f)],
                                         da[static_cast<std::size_t>(f)]);
          }
        }
        cached_segment = r.segment;
        cached_sample = r.sample;
      }
      const auto uj = static_cast<std::size_t>(r.joint);
      const double sign = in.gain_deg_per_v[uj] >= 0.0 ? 1.0 : -1.0;
      col.setZero();
      for (int c = 0; c < ng; ++c) col(c) = sign * a(r.joint, c);
      const auto m = static_cast<std::size_t>(r.moving_index);
      if (direction * p.yd[s][m][r.sample] < 0.0) continue;
      int nuis = 0;
      {
        int count = 0;
        for (std::size_t si = 0; si < s; ++si) count += static_cast<int>(segs[si]->moving.size());
        nuis = ng + 3 * (count + r.moving_index);
      }
      col(nuis) = p.ydd[s][m][r.sample];
      col(nuis + 1) = p.yd[s][m][r.sample];
      col(nuis + 2) = std::tanh(p.yd[s][m][r.sample] / scale_v);
      double target = p.tau[s][m][r.sample];
      if (with_beta) {
        for (int f = 0; f < nf; ++f) {
          const double d = sign * da[static_cast<std::size_t>(f)].row(r.joint).dot(x);
          col(ng + nn + f) = d;
        }
      }
      ne.add(col, target, r.block);
    }
    return ne;
  };
  for (int iter = 0; iter <= max_iterations; ++iter) {
    const bool with_beta = iter > 0;
    last = build(with_beta, 0).solve();
    if (!last.ok) {
      fit.reason = "the offset least-squares problem is singular";
      return fit;
    }
    x = last.parameters.head(ng);
    fit.iterations = iter;
    if (!with_beta) continue;
    double max_step = 0.0;
    for (int f = 0; f < nf; ++f) {
      const double step = std::clamp(last.parameters(ng + nn + f), -0.3, 0.3);
      beta_rad[static_cast<std::size_t>(free[static_cast<std::size_t>(f)])] += step;
      max_step = std::max(max_step, std::abs(step));
    }
    if (max_step < 1e-7) break;
  }
  // The last solve holds the covariance of the final step, i.e. of the offsets.
  fit.ok = true;
  fit.blocks = last.blocks;
  fit.offset_deg.assign(static_cast<std::size_t>(n), 0.0);
  fit.offset_sd_deg.assign(static_cast<std::size_t>(n), 0.0);
  fit.offset_identifiable.assign(static_cast<std::size_t>(n), false);
  for (int j = 0; j < n; ++j) {
    double b = std::remainder(beta_rad[static_cast<std::size_t>(j)], 2.0 * std::numbers::pi);
    fit.offset_deg[static_cast<std::size_t>(j)] = b / kRad;
  }
  for (int f = 0; f < nf; ++f) {
    const int c = ng + nn + f;
    const auto j = static_cast<std::size_t>(free[static_cast<std::size_t>(f)]);
    fit.offset_sd_deg[j] = std::sqrt(std::max(0.0, last.covariance(c, c))) / kRad;
    fit.offset_identifiable[j] = std::find(last.unidentifiable.begin(), last.unidentifiable.end(),
                                           c) == last.unidentifiable.end();
  }
  // Model error seen in the data: the same fit on the up-sweeps alone and on the down-sweeps
  // alone (one Gauss-Newton step from the joint solution). Friction or drive dynamics the model
  // lacks act differently in the two directions and pull the two apart.
  fit.offset_split_deg.assign(static_cast<std::size_t>(n), 0.0);
  {
    const LinearFit up = build(true, 1).solve();
    const LinearFit down = build(true, -1).solve();
    if (up.ok && down.ok) {
      for (int f = 0; f < nf; ++f) {
        const int c = ng + nn + f;
        const auto j = static_cast<std::size_t>(free[static_cast<std::size_t>(f)]);
        fit.offset_split_deg[j] = (up.parameters(c) - down.parameters(c)) / kRad;
      }
    }
  }
  fit.first_moment_kg_m.assign(x.data(), x.data() + x.size());
  // Residual RMS per joint at the solution.
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  std::vector<long> cnt(static_cast<std::size_t>(n), 0);
  {
    const Eigen::VectorXd& prm = last.parameters;
    int cached_segment = -1;
    std::size_t cached_sample = static_cast<std::size_t>(-1);
    for (const Row& r : p.rows) {
      const auto s = static_cast<std::size_t>(r.segment);
      if (r.segment != cached_segment || r.sample != cached_sample) {
        for (int j = 0; j < n; ++j) {
          const auto uj = static_cast<std::size_t>(j);
          theta(j) = in.gain_deg_per_v[uj] * kRad * p.q[s][uj][r.sample] + beta_rad[uj];
        }
        forward_kinematics(chain, cd, theta);
        gravity_regressor(chain, cd, a);
        cached_segment = r.segment;
        cached_sample = r.sample;
      }
      const auto uj = static_cast<std::size_t>(r.joint);
      const double sign = in.gain_deg_per_v[uj] >= 0.0 ? 1.0 : -1.0;
      int count = 0;
      for (std::size_t si = 0; si < s; ++si) count += static_cast<int>(segs[si]->moving.size());
      const int nuis = ng + 3 * (count + r.moving_index);
      const auto m = static_cast<std::size_t>(r.moving_index);
      const double model = sign * a.row(r.joint).dot(x) + prm(nuis) * p.ydd[s][m][r.sample] +
                           prm(nuis + 1) * p.yd[s][m][r.sample] +
                           prm(nuis + 2) * std::tanh(p.yd[s][m][r.sample] / scale_v);
      const double e = p.tau[s][m][r.sample] - model;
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
