#include "estimator/single_joint_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

// The sweep speed is the 90th percentile of |ds/dt|: the turning points and the rare fast
// transients both stay out of it.
constexpr double kSweepSpeedQuantile = 0.9;
// The full cosine fit has six parameters: fewer than ten rows each leave it to noise.
constexpr std::size_t kMinCosineRows = 60;
// A rate found within this fraction of the log search interval of its ends sits on the
// boundary: the true optimum is probably outside.
constexpr double kEdgeMarginFraction = 0.02;
// Bracket of the rate search in log k: far below the gains' cycle-to-cycle spread (3e-5 to 6e-5
// relative on two-link).
constexpr double kLogRateTolerance = 2.5e-8;

// The usable samples of a series, every `decimation`-th one, smoothed: one entry per row.
struct Smoothed {
  std::vector<double> y, yd, ydd, tau;
  std::vector<int> block;
  int blocks = 1;
};

Smoothed prepare(const JointSeries& series, const BatchOptions& o, double min_speed_fraction) {
  std::vector<double> smoothed_y, smoothed_tau;
  smooth_zero_phase(series.s, o.smoothing_omega_rad_per_s, o.smoothing_stages, series.dt_s,
                    smoothed_y);
  smooth_zero_phase(series.torque_n_m, o.smoothing_omega_rad_per_s, o.smoothing_stages, series.dt_s,
                    smoothed_tau);
  const std::size_t n = series.s.size();
  const auto edge = static_cast<std::size_t>(o.edge_s / series.dt_s);
  const std::size_t begin = std::max(series.first, edge);
  const std::size_t end = n > edge ? n - edge : 0;
  const auto step = static_cast<std::size_t>(std::max(1, o.decimation));
  // A sample is usable only if no invalid sample lies within the smoothing reach.
  const auto reach = static_cast<std::size_t>(kSmoothingReachTimeConstants * o.smoothing_stages /
                                              o.smoothing_omega_rad_per_s / series.dt_s);
  std::vector<std::size_t> bad;
  for (std::size_t i = 0; i < series.valid.size() && i < n; ++i) {
    if (series.valid[i] == 0) bad.push_back(i);
  }
  const auto block_len = static_cast<std::size_t>(std::max(1.0, series.block_s / series.dt_s));
  Smoothed out;
  const std::size_t capacity = end > begin ? (end - begin) / step + 1 : 0;
  out.y.reserve(capacity);
  out.yd.reserve(capacity);
  out.ydd.reserve(capacity);
  out.tau.reserve(capacity);
  out.block.reserve(capacity);
  std::size_t b = 0;  // the first invalid sample not yet out of reach behind i
  for (std::size_t i = begin; i < end && n >= 3; i += step) {
    while (b < bad.size() && bad[b] + reach < i) ++b;
    if (b < bad.size() && bad[b] <= i + reach) continue;
    const Derivatives d = derivatives_at(smoothed_y, i, series.dt_s);
    out.y.push_back(smoothed_y[i]);
    out.yd.push_back(d.rate);
    out.ydd.push_back(d.acceleration);
    out.tau.push_back(smoothed_tau[i]);
    out.block.push_back(static_cast<int>((i - begin) / block_len));
  }
  if (min_speed_fraction > 0.0 && !out.y.empty()) {
    std::vector<std::size_t> all(out.y.size());
    for (std::size_t r = 0; r < all.size(); ++r) all[r] = r;
    const std::vector<std::size_t> keep = fast_rows(all, out.yd, min_speed_fraction);
    Smoothed fast;
    for (std::size_t r : keep) {
      fast.y.push_back(out.y[r]);
      fast.yd.push_back(out.yd[r]);
      fast.ydd.push_back(out.ydd[r]);
      fast.tau.push_back(out.tau[r]);
      fast.block.push_back(out.block[r]);
    }
    out = std::move(fast);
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
  const auto at =
      static_cast<std::ptrdiff_t>(kSweepSpeedQuantile * static_cast<double>(sorted.size() - 1));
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
  if (d.y.size() < static_cast<std::size_t>(4 * cols)) return fit;
  NormalEquations ne(cols, d.blocks);
  Eigen::VectorXd x(cols);
  for (std::size_t i = 0; i < d.y.size(); ++i) {
    double p = 1.0;
    for (int k = 0; k <= gravity_degree; ++k) {
      x(k) = p;
      p *= d.y[i];
    }
    x(gravity_degree + 1) = d.ydd[i];
    x(gravity_degree + 2) = d.yd[i];
    x(gravity_degree + 3) = std::tanh(d.yd[i] / options.coulomb_velocity_scale);
    ne.add(x, d.tau[i], d.block[i]);
  }
  const LinearFit lf = ne.solve();
  // A series that does not separate the parameters (a joint that never moved) has no answer.
  if (!lf.ok || !lf.unidentifiable.empty()) return fit;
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
  for (std::size_t i = 0; i < d.y.size(); ++i) {
    const double c = std::cos(k * d.y[i]);
    const double s = std::sin(k * d.y[i]);
    x(0) = d.ydd[i];
    x(1) = d.yd[i];
    x(2) = std::tanh(d.yd[i] / o.coulomb_velocity_scale);
    x(3) = c;
    x(4) = s;
    if (with_rate_column) x(5) = d.y[i] * (-p_coef * s + q_coef * c);
    ne.add(x, d.tau[i], d.block[i]);
  }
  return ne.solve();
}

// The rate search needs only the residual sum of squares at each trial rate, never the cluster
// covariance: the columns that do not depend on the rate (inertia, viscous, Coulomb) and the
// torque are summed once, and a trial adds only its cos and sin columns. The search evaluates
// the residual about 35 times, and the full normal equations per trial were most of a
// calibration's batch work.
class CosineSearch {
 public:
  /// `d` must outlive the search.
  CosineSearch(const Smoothed& d, const BatchOptions& o) : d_(d) {
    const std::size_t n = d.y.size();
    fixed_.resize(n);
    fixed_gram_.setZero();
    fixed_torque_.setZero();
    for (std::size_t r = 0; r < n; ++r) {
      fixed_[r] = Eigen::Vector3d(d.ydd[r], d.yd[r], std::tanh(d.yd[r] / o.coulomb_velocity_scale));
      fixed_gram_.noalias() += fixed_[r] * fixed_[r].transpose();
      fixed_torque_ += fixed_[r] * d.tau[r];
      torque_sq_ += d.tau[r] * d.tau[r];
    }
  }

  /// Residual sum of squares of the linear fit at rate k; NaN when the normal matrix is not
  /// positive definite (the caller then uses the general solver).
  [[nodiscard]] double rss(double k) const {
    Eigen::Matrix<double, 3, 2> cross = Eigen::Matrix<double, 3, 2>::Zero();
    double cc = 0.0, cs = 0.0, ss = 0.0, ct = 0.0, st = 0.0;
    for (std::size_t r = 0; r < d_.y.size(); ++r) {
      const double c = std::cos(k * d_.y[r]);
      const double s = std::sin(k * d_.y[r]);
      cross.col(0) += c * fixed_[r];
      cross.col(1) += s * fixed_[r];
      cc += c * c;
      cs += c * s;
      ss += s * s;
      ct += c * d_.tau[r];
      st += s * d_.tau[r];
    }
    Matrix5 a;
    a.topLeftCorner<3, 3>() = fixed_gram_;
    a.topRightCorner<3, 2>() = cross;
    a.bottomLeftCorner<2, 3>() = cross.transpose();
    a.bottomRightCorner<2, 2>() << cc, cs, cs, ss;
    Vector5 b;
    b << fixed_torque_, ct, st;
    // Column scaling: the inertia column is orders of magnitude larger than cos and sin.
    const Vector5 scale = a.diagonal().cwiseSqrt().cwiseInverse();
    if (!scale.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    const Matrix5 as = scale.asDiagonal() * a * scale.asDiagonal();
    const Vector5 bs = scale.cwiseProduct(b);
    const Eigen::LDLT<Matrix5> ldlt(as);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
        !(ldlt.vectorD().minCoeff() > 1e-10 * ldlt.vectorD().maxCoeff())) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return std::max(0.0, torque_sq_ - bs.dot(ldlt.solve(bs)));
  }

 private:
  using Matrix5 = Eigen::Matrix<double, 5, 5>;
  using Vector5 = Eigen::Matrix<double, 5, 1>;
  const Smoothed& d_;
  std::vector<Eigen::Vector3d> fixed_;
  Eigen::Matrix3d fixed_gram_;
  Eigen::Vector3d fixed_torque_;
  double torque_sq_ = 0.0;
};

// Brent's minimisation on [lo, hi]: parabolic steps through the three best points where they
// behave, golden-section steps where not; stops when the bracket is within 4 * tol. On the
// smooth residual of the rate search it needs about a third of the evaluations of a pure
// golden-section search to the same bracket.
template <typename F>
double minimise_brent(F&& f, double lo, double hi, double tol) {
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  double a = lo, b = hi;
  double x = a + kGolden * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx;
  double d = 0.0, e = 0.0;
  constexpr int kMaxSteps = 100;  // a safeguard: the rate search converges in about 35
  for (int it = 0; it < kMaxSteps; ++it) {
    const double m = 0.5 * (a + b);
    if (std::abs(x - m) <= 2.0 * tol - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol && std::isfinite(fx) && std::isfinite(fw) && std::isfinite(fv)) {
      double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double previous = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * previous) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < 2.0 * tol || b - u < 2.0 * tol) d = m >= x ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      e = x >= m ? a - x : b - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol ? x + d : x + (d >= 0.0 ? tol : -tol);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return x;
}

}  // namespace

CosineFit fit_cosine(const JointSeries& series, const BatchOptions& options, double initial_rate,
                     double search_ratio) {
  CosineFit fit;
  if (!(initial_rate > 0.0) || !std::isfinite(initial_rate)) return fit;
  const Smoothed d = prepare(series, options, options.min_speed_fraction);
  if (d.y.size() < kMinCosineRows) return fit;
  const CosineSearch search(d, options);
  auto rss = [&](double k) {
    const double fast = search.rss(k);
    if (std::isfinite(fast)) return fast;
    const LinearFit f = cosine_inner(d, options, k, false, 0.0, 0.0);
    return f.ok ? f.rss : std::numeric_limits<double>::infinity();
  };
  const double k = std::exp(minimise_brent(
      [&](double log_k) { return rss(std::exp(log_k)); }, std::log(initial_rate / search_ratio),
      std::log(initial_rate * search_ratio), kLogRateTolerance));
  const double margin = std::log(search_ratio) * kEdgeMarginFraction;
  if (std::log(k) < std::log(initial_rate / search_ratio) + margin ||
      std::log(k) > std::log(initial_rate * search_ratio) - margin) {
    return fit;  // the optimum is not inside the search interval: no trustworthy rate
  }
  const LinearFit inner = cosine_inner(d, options, k, false, 0.0, 0.0);
  // Columns in the null space (a joint that never moved): the minimum-norm answer is no answer.
  if (!inner.ok || !inner.unidentifiable.empty()) return fit;
  const double p = inner.parameters(3);
  const double q = inner.parameters(4);
  // Linearised problem at the optimum, for the joint covariance including the rate.
  const LinearFit full = cosine_inner(d, options, k, true, p, q);
  if (!full.ok || !full.unidentifiable.empty()) return fit;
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
