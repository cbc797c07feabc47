#pragma once
// The WHERE clause of a filtered query, built from the conditions a filter asks for, and the
// binding of the named parameters (":device", ":since", ...) those conditions use.

#include <optional>
#include <string>
#include <string_view>

#include "daemon/store/connection.hpp"

namespace gravitas::daemon::store {

class WhereClause {
 public:
  /// Adds `condition` (SQL, may use named parameters), joined to the others with AND.
  WhereClause& add(std::string_view condition);
  /// Adds `condition` only when `wanted`.
  WhereClause& add_if(bool wanted, std::string_view condition) {
    return wanted ? add(condition) : *this;
  }
  /// " WHERE a AND b", or "" when no condition was added.
  [[nodiscard]] const std::string& sql() const { return sql_; }

 private:
  std::string sql_;
};

/// Binds `*value` to the parameter `name` (":device") if the statement uses it and `value` is set.
template <class T>
void bind_if_used(Statement& statement, const char* name, const std::optional<T>& value) {
  if (const int index = statement.parameter_index(name); index != 0 && value) {
    statement.bind(index, *value);
  }
}

/// Binds the parameters every filtered query shares (":device", ":joint", ":since", ":until")
/// from the like-named optional fields of `filter`.
template <class Filter>
void bind_device_joint_time(Statement& statement, const Filter& filter) {
  bind_if_used(statement, ":device", filter.device_id);
  bind_if_used(statement, ":joint", filter.joint);
  bind_if_used(statement, ":since", filter.since_unix_s);
  bind_if_used(statement, ":until", filter.until_unix_s);
}

/// `sql` with its ORDER BY: `oldest_first`, or, when `limited`, only the newest :limit rows
/// (an inner query ordered by `newest_first`), still returned in the order `outer_oldest_first`
/// (the same columns, by the names the inner query gives them).
[[nodiscard]] std::string newest_rows_oldest_first(const std::string& sql, bool limited,
                                                   std::string_view newest_first,
                                                   std::string_view outer_oldest_first,
                                                   std::string_view oldest_first);

}  // namespace gravitas::daemon::store
