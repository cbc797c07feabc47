#include "estimator/single_joint_fit.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

struct Smoothed {
  std::vector<double> y, yd, ydd, tau;
  std::vector<std::size_t> rows;
  std::vector<int> block;
  int blocks = 1;
};

Smoothed prepare(const JointSeries& series, const BatchOptions& o, double min_speed_fraction) {
  Smoothed out;
  smooth_zero_phase(series.s, o.smoothing_omega_rad_per_s, o.smoothing_stages, series.dt_s, out.y);
  smooth_zero_phase(series.torque_n_m, o.smoothing_omega_rad_per_s, o.smoothing_stages, series.dt_s,
                    out.tau);
  differentiate(out.y, series.dt_s, out.yd, out.ydd);
  const std::size_t n = series.s.size();
  const auto edge = static_cast<std::size_t>(o.edge_s / series.dt_s);
  const std::size_t begin = std::max(series.first, edge);
  const std::size_t end = n > edge ? n - edge : 0;
  const auto step = static_cast<std::size_t>(std::max(1, o.decimation));
  // A sample is usable only if no invalid sample lies within the smoothing reach.
  const auto reach = static_cast<std::size_t>(4.0 * o.smoothing_stages /
                                              o.smoothing_omega_rad_per_s / series.dt_s);
  std::vector<std::size_t> last_bad(n, static_cast<std::size_t>(-1));
  std::size_t bad = static_cast<std::size_t>(-1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!series.valid.empty() && series.valid[i] == 0) bad = i;
    last_bad[i] = bad;
  }
  std::size_t next_bad = static_cast<std::size_t>(-1);
  std::vector<std::size_t> next(n, next_bad);
  for (std::size_t i = n; i-- > 0;) {
    if (!series.valid.empty() && series.valid[i] == 0) next_bad = i;
    next[i] = next_bad;
  }
  const auto block_len = static_cast<std::size_t>(std::max(1.0, series.block_s / series.dt_s));
  for (std::size_t i = begin; i < end; i += step) {
    const bool near_bad =
        (last_bad[i] != static_cast<std::size_t>(-1) && i - last_bad[i] <= reach) ||
        (next[i] != static_cast<std::size_t>(-1) && next[i] - i <= reach);
    if (near_bad) continue;
    out.rows.push_back(i);
    out.block.push_back(static_cast<int>((i - begin) / block_len));
  }
  if (min_speed_fraction > 0.0) {
    std::vector<std::size_t> all(out.rows.size());
    for (std::size_t r = 0; r < all.size(); ++r) all[r] = out.rows[r];
    const std::vector<std::size_t> keep = fast_rows(all, out.yd, min_speed_fraction);
    std::vector<std::size_t> rows;
    std::vector<int> block;
    std::size_t r = 0;
    for (std::size_t i : keep) {
      while (out.rows[r] != i) ++r;
      rows.push_back(i);
      block.push_back(out.block[r]);
    }
    out.rows = std::move(rows);
    out.block = std::move(block);
  }
  out.blocks = out.block.empty() ? 1 : out.block.back() + 1;
  return out;
}

}  // namespace

std::vector<std::size_t> fast_rows(const std::vector<std::size_t>& rows,
                                   const std::vector<double>& rate, double fraction) {
  if (!(fraction > 0.0) || rows.empty()) return rows;
  std::vector<double> speed(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) speed[r] = std::abs(rate[rows[r]]);
  std::vector<double> sorted = speed;
  const auto at = static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), sorted.begin() + at, sorted.end());
  const double threshold = fraction * sorted[static_cast<std::size_t>(at)];
  std::vector<std::size_t> out;
  out.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (speed[r] >= threshold) out.push_back(rows[r]);
  }
  return out;
}

FrictionFit fit_friction(const JointSeries& series, const BatchOptions& options,
                         int gravity_degree) {
  FrictionFit fit;
  const Smoothed d = prepare(series, options, 0.0);
  const int cols = gravity_degree + 1 + 3;
  if (d.rows.size() < static_cast<std::size_t>(4 * cols)) return fit;
  NormalEquations ne(cols, d.blocks);
  Eigen::VectorXd x(cols);
  for (std::size_t r = 0; r < d.rows.size(); ++r) {
    const std::size_t i = d.rows[r];
    double p = 1.0;
    for (int k = 0; k <= gravity_degree; ++k) {
      x(k) = p;
      p *= d.y[i];
    }
    x(gravity_degree + 1) = d.ydd[i];
    x(gravity_degree + 2) = d.yd[i];
    x(gravity_degree + 3) = std::tanh(d.yd[i] / options.coulomb_velocity_scale);
    ne.add(x, d.tau[i], d.block[r]);
  }
  const LinearFit lf = ne.solve();
  if (!lf.ok) return fit;
  fit.ok = true;
  fit.viscous_n_m_s = lf.parameters(gravity_degree + 2);
  fit.coulomb_n_m = lf.parameters(gravity_degree + 3);
  fit.viscous_sd_n_m_s =
      std::sqrt(std::max(0.0, lf.covariance(gravity_degree + 2, gravity_degree + 2)));
  fit.coulomb_sd_n_m =
      std::sqrt(std::max(0.0, lf.covariance(gravity_degree + 3, gravity_degree + 3)));
  fit.residual_rms_n_m = std::sqrt(lf.rss / static_cast<double>(lf.rows));
  return fit;
}

namespace {

LinearFit cosine_inner(const Smoothed& d, const BatchOptions& o, double k, bool with_rate_column,
                       double p_coef, double q_coef) {
  const int cols = with_rate_column ? 6 : 5;
  NormalEquations ne(cols, d.blocks);
  Eigen::VectorXd x(cols);
  for (std::size_t r = 0; r < d.rows.size(); ++r) {
    const std::size_t i = d.rows[r];
    const double c = std::cos(k * d.y[i]);
    const double s = std::sin(k * d.y[i]);
    x(0) = d.ydd[i];
    x(1) = d.yd[i];
    x(2) = std::tanh(d.yd[i] / o.coulomb_velocity_scale);
    x(3) = c;
    x(4) = s;
    if (with_rate_column) x(5) = d.y[i] * (-p_coef * s + q_coef * c);
    ne.add(x, d.tau[i], d.block[r]);
  }
  return ne.solve();
}

}  // namespace

CosineFit fit_cosine(const JointSeries& series, const BatchOptions& options, double initial_rate,
                     double search_ratio) {
  CosineFit fit;
  if (!(initial_rate > 0.0) || !std::isfinite(initial_rate)) return fit;
  const Smoothed d = prepare(series, options, options.min_speed_fraction);
  if (d.rows.size() < 60) return fit;
  auto rss = [&](double k) {
    const LinearFit f = cosine_inner(d, options, k, false, 0.0, 0.0);
    return f.ok ? f.rss : std::numeric_limits<double>::infinity();
  };
  // Golden-section search for the rate in log space.
  double lo = std::log(initial_rate / search_ratio);
  double hi = std::log(initial_rate * search_ratio);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - phi * (hi - lo);
  double b = lo + phi * (hi - lo);
  double fa = rss(std::exp(a));
  double fb = rss(std::exp(b));
  for (int it = 0; it < 40 && hi - lo > 1e-7; ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - phi * (hi - lo);
      fa = rss(std::exp(a));
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + phi * (hi - lo);
      fb = rss(std::exp(b));
    }
  }
  const double k = std::exp(0.5 * (lo + hi));
  const double margin = std::log(search_ratio) * 0.02;
  if (std::log(k) < std::log(initial_rate / search_ratio) + margin ||
      std::log(k) > std::log(initial_rate * search_ratio) - margin) {
    return fit;  // the optimum is not inside the search interval: no trustworthy rate
  }
  const LinearFit inner = cosine_inner(d, options, k, false, 0.0, 0.0);
  if (!inner.ok) return fit;
  const double p = inner.parameters(3);
  const double q = inner.parameters(4);
  // Linearised problem at the optimum, for the joint covariance including the rate.
  const LinearFit full = cosine_inner(d, options, k, true, p, q);
  if (!full.ok) return fit;
  fit.ok = true;
  fit.rate_rad_per_unit = k;
  fit.rate_sd = std::sqrt(std::max(0.0, full.covariance(5, 5)));
  fit.amplitude_n_m = std::hypot(p, q);
  fit.phase_rad = std::atan2(q, p);
  fit.sign_alpha = p >= 0.0 ? 1.0 : -1.0;
  fit.inertia_n_m_s2 = inner.parameters(0);
  fit.viscous_n_m_s = inner.parameters(1);
  fit.coulomb_n_m = inner.parameters(2);
  fit.residual_rms_n_m = std::sqrt(inner.rss / static_cast<double>(inner.rows));
  fit.blocks = full.blocks;
  return fit;
}

}  // namespace gravitas::estimator
