#pragma once
// The columns of joint_results, as one table. The four key columns come first; every other
// column is one JointColumn, and the INSERT column list, its placeholders, the binding of a
// JointResult, the SELECT list and the reading back are all generated from kJointColumns, in its
// order. tests/store/open_test.cpp checks the table against the schema of every version.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "daemon/store/connection.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::store {

/// Written by the caller of joint_insert_sql() as parameters ?1..?4, in this order.
inline constexpr std::array<std::string_view, 4> kJointKeyColumns{"device_ref", "joint",
                                                                  "started_unix_s", "cycle_ref"};

struct JointColumn {
  std::string_view name;
  /// Schema version that added the column; a file of an older version reads it as NULL.
  int since_version = 1;
  void (*bind)(Statement& statement, int parameter, const estimator::JointResult& joint);
  /// Reads column `column` of `row` into `joint`; `joint.joint` is already set (errors name it).
  void (*read)(const Statement& row, int column, estimator::JointResult& joint,
               const Connection& connection);
};

namespace joint_column {

void bind_status(Statement& statement, int parameter, const estimator::JointResult& joint);
void read_status(const Statement& row, int column, estimator::JointResult& joint,
                 const Connection& connection);
void bind_reason(Statement& statement, int parameter, const estimator::JointResult& joint);
void read_reason(const Statement& row, int column, estimator::JointResult& joint,
                 const Connection& connection);
void bind_polynomial(Statement& statement, int parameter, const estimator::JointResult& joint);
void read_polynomial(const Statement& row, int column, estimator::JointResult& joint,
                     const Connection& connection);
void bind_cause(Statement& statement, int parameter, const estimator::JointResult& joint);
/// NULL (rows written before the cause was stored) reads as FailureCause::kNone.
void read_cause(const Statement& row, int column, estimator::JointResult& joint,
                const Connection& connection);

template <double estimator::JointResult::*Field>
void bind_real(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, joint.*Field);
}
template <double estimator::JointResult::*Field>
void read_real(const Statement& row, int column, estimator::JointResult& joint,
               const Connection& /*connection*/) {
  joint.*Field = row.column_double(column);
}
template <estimator::Interval estimator::JointResult::*Field, std::size_t End>
void bind_bound(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, (joint.*Field)[End]);
}
template <estimator::Interval estimator::JointResult::*Field, std::size_t End>
void read_bound(const Statement& row, int column, estimator::JointResult& joint,
                const Connection& /*connection*/) {
  (joint.*Field)[End] = row.column_double(column);
}

/// A REAL column holding `Field`.
template <double estimator::JointResult::*Field>
constexpr JointColumn real(std::string_view name, int since_version = 1) {
  return {name, since_version, &bind_real<Field>, &read_real<Field>};
}
/// A REAL column holding the lower (End 0) or upper (End 1) bound of the interval `Field`.
template <estimator::Interval estimator::JointResult::*Field, std::size_t End>
constexpr JointColumn bound(std::string_view name) {
  static_assert(End < 2);
  return {name, 1, &bind_bound<Field, End>, &read_bound<Field, End>};
}

}  // namespace joint_column

inline constexpr std::array kJointColumns{
    JointColumn{"status", 1, &joint_column::bind_status, &joint_column::read_status},
    JointColumn{"reason", 1, &joint_column::bind_reason, &joint_column::read_reason},
    joint_column::real<&estimator::JointResult::gain_deg_per_v>("gain_deg_per_v"),
    joint_column::real<&estimator::JointResult::offset_deg>("offset_deg"),
    joint_column::bound<&estimator::JointResult::gain_ci95_deg_per_v, 0>("gain_ci95_low_deg_per_v"),
    joint_column::bound<&estimator::JointResult::gain_ci95_deg_per_v, 1>(
        "gain_ci95_high_deg_per_v"),
    joint_column::bound<&estimator::JointResult::offset_ci95_deg, 0>("offset_ci95_low_deg"),
    joint_column::bound<&estimator::JointResult::offset_ci95_deg, 1>("offset_ci95_high_deg"),
    joint_column::real<&estimator::JointResult::converged_after_s>("converged_after_s"),
    joint_column::real<&estimator::JointResult::gravity_moment_n_m>("gravity_moment_n_m"),
    joint_column::real<&estimator::JointResult::inertia_kg_m2>("inertia_kg_m2"),
    joint_column::real<&estimator::JointResult::coulomb_friction_n_m>("coulomb_friction_n_m"),
    joint_column::real<&estimator::JointResult::viscous_friction_n_m_s_per_rad>(
        "viscous_friction_n_m_s_per_rad"),
    JointColumn{"polynomial_json", 1, &joint_column::bind_polynomial,
                &joint_column::read_polynomial},
    joint_column::real<&estimator::JointResult::torque_residual_rms_n_m>("torque_residual_rms_n_m"),
    joint_column::real<&estimator::JointResult::max_current_fraction>("max_current_fraction"),
    joint_column::real<&estimator::JointResult::true_gain_deg_per_v>("true_gain_deg_per_v"),
    joint_column::real<&estimator::JointResult::true_offset_deg>("true_offset_deg"),
    joint_column::real<&estimator::JointResult::reversal_distortion>("reversal_distortion", 4),
    JointColumn{"cause", 6, &joint_column::bind_cause, &joint_column::read_cause},
};

/// "INSERT INTO joint_results(<key columns>, <kJointColumns>) VALUES (?1, ..., ?N)".
[[nodiscard]] std::string joint_insert_sql();
/// Binds every kJointColumns value of `joint` as parameters `first`, `first` + 1, ...
void bind_joint_columns(Statement& statement, int first, const estimator::JointResult& joint);
/// kJointColumns as a SELECT list for a file of `schema_version`, each prefixed with `alias.`
/// (none when empty); a column the file predates is selected as NULL.
[[nodiscard]] std::string joint_select_list(int schema_version, std::string_view alias);
/// Reads the columns of a joint_select_list() starting at column `first` of `row`.
[[nodiscard]] estimator::JointResult read_joint_columns(const Statement& row, int first,
                                                        int joint_number,
                                                        const Connection& connection);

}  // namespace gravitas::daemon::store
