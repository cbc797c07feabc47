#pragma once
// Linear least squares from accumulated normal equations, with a rank-revealing solve and a
// cluster-robust ("sandwich") covariance: the rows are grouped into blocks of consecutive samples
// (for example one excitation period each), and the spread of the per-block scores measures the
// uncertainty, so correlated residuals and slowly varying model error widen the interval instead
// of being mistaken for white noise. Offline only (heap allowed).

#include <Eigen/Core>
#include <vector>

namespace gravitas::estimator {

struct LinearFit {
  bool ok = false;
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;  ///< cluster-robust, small-sample corrected
  double rss = 0.0;            ///< residual sum of squares
  long rows = 0;
  int rank = 0;
  int blocks = 0;  ///< blocks that received rows (the covariance's degrees of freedom + 1)
  /// Columns whose parameter lies (partly) in the numerical null space: not identifiable.
  std::vector<int> unidentifiable;
};

class NormalEquations {
 public:
  NormalEquations(int columns, int blocks);
  /// Adds row x (size columns()) with observation y to `block`, 0 <= block < the constructor's
  /// `blocks` (checked: a bug otherwise).
  void add(const Eigen::Ref<const Eigen::VectorXd>& x, double y, int block, double weight = 1.0);
  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] long rows() const { return rows_; }
  /// Solves; eigenvalues of the column-scaled normal matrix below `relative_tolerance` times the
  /// largest are treated as zero.
  [[nodiscard]] LinearFit solve(double relative_tolerance = 1e-10) const;

 private:
  int columns_;
  long rows_ = 0;
  double yy_ = 0.0;
  std::vector<Eigen::MatrixXd> block_xtx_;
  std::vector<Eigen::VectorXd> block_xty_;
  std::vector<long> block_rows_;
};

/// Two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom (dof >= 1).
[[nodiscard]] double student_t_975(int dof);

}  // namespace gravitas::estimator
