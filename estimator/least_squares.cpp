#include "estimator/least_squares.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plant/demand.hpp"

namespace gravitas::estimator {

namespace {
// A parameter whose share of a dropped eigenvector exceeds this is reported unidentifiable
// (0.05 squared: it carries more than a quarter of a percent of that direction).
constexpr double kWeakComponent = 0.05;
}  // namespace

NormalEquations::NormalEquations(int columns, int blocks)
    : columns_(columns),
      block_xtx_(static_cast<std::size_t>(std::max(blocks, 1)),
                 Eigen::MatrixXd::Zero(columns, columns)),
      block_xty_(static_cast<std::size_t>(std::max(blocks, 1)), Eigen::VectorXd::Zero(columns)),
      block_rows_(static_cast<std::size_t>(std::max(blocks, 1)), 0) {
  if (columns < 1 || blocks < 1) {
    throw std::invalid_argument("least squares: need at least one column and one block");
  }
}

void NormalEquations::add(const Eigen::Ref<const Eigen::VectorXd>& x, double y, int block,
                          double weight) {
  // Callers number the blocks from the rows they built the equations for.
  GRAVITAS_DEMAND(block >= 0 && block < static_cast<int>(block_rows_.size()));
  const auto b = static_cast<std::size_t>(block);
  // Only the block's lower triangle, with no temporary: this runs once per recorded sample (a
  // heap vector and two generic rank updates per row were a tenth of a calibration's wall time).
  // The totals are the sums of the blocks, formed in solve(). Zero entries are skipped: the
  // offset fit's rows carry the nuisance columns of every other sweep as zeros.
  Eigen::MatrixXd& block_xtx = block_xtx_[b];
  Eigen::VectorXd& block_xty = block_xty_[b];
  for (Eigen::Index j = 0; j < columns_; ++j) {
    const double wxj = weight * x(j);
    if (wxj == 0.0) continue;
    for (Eigen::Index i = j; i < columns_; ++i) block_xtx(i, j) += wxj * x(i);
    block_xty(j) += wxj * y;
  }
  yy_ += weight * y * y;
  ++block_rows_[b];
  ++rows_;
}

LinearFit NormalEquations::solve(double relative_tolerance) const {
  LinearFit fit;
  fit.rows = rows_;
  const int n = columns_;
  Eigen::MatrixXd xtx = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd xty = Eigen::VectorXd::Zero(n);
  for (std::size_t b = 0; b < block_rows_.size(); ++b) {
    xtx += block_xtx_[b];
    xty += block_xty_[b];
  }
  Eigen::MatrixXd a = xtx.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale(i) = a(i, i) > 0.0 ? 1.0 / std::sqrt(a(i, i)) : 0.0;
  const Eigen::MatrixXd as = scale.asDiagonal() * a * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(as);
  if (eig.info() != Eigen::Success || !as.allFinite()) return fit;
  const double max_ev = eig.eigenvalues().maxCoeff();
  if (!(max_ev > 0.0)) return fit;
  Eigen::VectorXd inv_ev = Eigen::VectorXd::Zero(n);
  std::vector<bool> weak(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i) {
    const double ev = eig.eigenvalues()(i);
    if (ev > relative_tolerance * max_ev) {
      inv_ev(i) = 1.0 / ev;
      ++fit.rank;
    } else {
      const auto v = eig.eigenvectors().col(i);
      for (int c = 0; c < n; ++c) {
        if (std::abs(v(c)) > kWeakComponent || scale(c) == 0.0)
          weak[static_cast<std::size_t>(c)] = true;
      }
    }
  }
  for (int c = 0; c < n; ++c) {
    if (weak[static_cast<std::size_t>(c)]) fit.unidentifiable.push_back(c);
  }
  const Eigen::MatrixXd pinv_s =
      eig.eigenvectors() * inv_ev.asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::MatrixXd bread = scale.asDiagonal() * pinv_s * scale.asDiagonal();
  fit.parameters = bread * xty;
  fit.rss =
      std::max(0.0, yy_ - 2.0 * fit.parameters.dot(xty) + fit.parameters.dot(a * fit.parameters));

  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
  int used = 0;
  for (std::size_t b = 0; b < block_rows_.size(); ++b) {
    if (block_rows_[b] == 0) continue;
    ++used;
    const Eigen::MatrixXd bx = block_xtx_[b].selfadjointView<Eigen::Lower>();
    const Eigen::VectorXd g = block_xty_[b] - bx * fit.parameters;
    meat.noalias() += g * g.transpose();
  }
  fit.blocks = used;
  if (used >= 2) {
    const double correction = static_cast<double>(used) / (used - 1);
    fit.covariance = correction * bread * meat * bread;
  } else {
    const double dof = static_cast<double>(std::max<long>(1, rows_ - fit.rank));
    fit.covariance = (fit.rss / dof) * bread;
  }
  fit.ok = fit.parameters.allFinite() && fit.covariance.allFinite();
  return fit;
}

double student_t_975(int dof) {
  static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                      2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                      2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                      2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return kTable[0];
  if (dof <= 30) return kTable[dof - 1];
  return 1.960 + 2.4 / dof;  // within 0.2 % of the exact quantile above 30
}

}  // namespace gravitas::estimator
