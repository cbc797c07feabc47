#include "daemon/store/joint_columns.hpp"

#include <sqlite3.h>

#include <stdexcept>

#include "daemon/store/json_columns.hpp"
#include "daemon/store/schema.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::store {

namespace {

constexpr bool columns_are_consistent() {
  for (std::size_t i = 0; i < kJointColumns.size(); ++i) {
    const auto& column = kJointColumns[i];
    // (Not bind/read against nullptr: GCC cannot fold a function address comparison under
    // -fsanitize=address, and every entry is built with both.)
    if (column.since_version < 1 || column.since_version > kSchemaVersion) {
      return false;
    }
    for (const auto key : kJointKeyColumns) {
      if (key == column.name) return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      // Names are distinct, and ALTER TABLE appends: a later version never precedes an earlier.
      if (kJointColumns[j].name == column.name ||
          kJointColumns[j].since_version > column.since_version) {
        return false;
      }
    }
  }
  return true;
}
static_assert(columns_are_consistent(),
              "kJointColumns: names must be distinct, not key columns, and in schema order");

}  // namespace

namespace joint_column {

void bind_status(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, estimator::joint_status_name(joint.status));
}

void read_status(const Statement& row, int column, estimator::JointResult& joint,
                 const Connection& connection) {
  try {
    joint.status = estimator::parse_joint_status(row.column_text(column));
  } catch (const std::invalid_argument& error) {
    throw StoreError("history database " + connection.path().string() + ": " + error.what(),
                     SQLITE_CORRUPT);
  }
}

void bind_reason(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, joint.reason);
}

void read_reason(const Statement& row, int column, estimator::JointResult& joint,
                 const Connection& /*connection*/) {
  joint.reason = row.column_text(column);
}

void bind_polynomial(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, numbers_json(joint.polynomial));
}

void read_polynomial(const Statement& row, int column, estimator::JointResult& joint,
                     const Connection& connection) {
  joint.polynomial = parse_numbers(row.column_text(column), connection,
                                   "polynomial of joint " + std::to_string(joint.joint));
}

void bind_cause(Statement& statement, int parameter, const estimator::JointResult& joint) {
  statement.bind(parameter, std::string(estimator::to_string(joint.cause)));
}

void read_cause(const Statement& row, int column, estimator::JointResult& joint,
                const Connection& connection) {
  const std::string cause = row.column_text(column);
  if (cause.empty()) {
    return;
  }
  const auto parsed = estimator::failure_cause_from_string(cause);
  if (!parsed) {
    throw StoreError("history database " + connection.path().string() +
                         ": unknown failure cause '" + cause + "' of joint " +
                         std::to_string(joint.joint),
                     SQLITE_CORRUPT);
  }
  joint.cause = *parsed;
}

}  // namespace joint_column

std::string joint_insert_sql() {
  std::string columns;
  std::string placeholders;
  int parameter = 0;
  const auto add = [&](std::string_view name) {
    if (parameter > 0) {
      columns += ", ";
      placeholders += ", ";
    }
    columns += name;
    placeholders += "?" + std::to_string(++parameter);
  };
  for (const auto key : kJointKeyColumns) add(key);
  for (const auto& column : kJointColumns) add(column.name);
  return "INSERT INTO joint_results(" + columns + ") VALUES (" + placeholders + ")";
}

void bind_joint_columns(Statement& statement, int first, const estimator::JointResult& joint) {
  int parameter = first;
  for (const auto& column : kJointColumns) {
    column.bind(statement, parameter++, joint);
  }
}

std::string joint_select_list(int schema_version, std::string_view alias) {
  std::string out;
  for (const auto& column : kJointColumns) {
    if (!out.empty()) {
      out += ", ";
    }
    if (schema_version < column.since_version) {
      out += "NULL";
    } else {
      if (!alias.empty()) {
        out += alias;
        out += '.';
      }
      out += column.name;
    }
  }
  return out;
}

estimator::JointResult read_joint_columns(const Statement& row, int first, int joint_number,
                                          const Connection& connection) {
  estimator::JointResult joint;
  joint.joint = joint_number;
  int index = first;
  for (const auto& column : kJointColumns) {
    column.read(row, index++, joint, connection);
  }
  return joint;
}

}  // namespace gravitas::daemon::store
