#include "daemon/store/where_clause.hpp"

namespace gravitas::daemon::store {

WhereClause& WhereClause::add(std::string_view condition) {
  sql_ += sql_.empty() ? " WHERE " : " AND ";
  sql_ += condition;
  return *this;
}

std::string newest_rows_oldest_first(const std::string& sql, bool limited,
                                     std::string_view newest_first,
                                     std::string_view outer_oldest_first,
                                     std::string_view oldest_first) {
  if (limited) {
    return "SELECT * FROM (" + sql + " ORDER BY " + std::string(newest_first) +
           " LIMIT :limit) ORDER BY " + std::string(outer_oldest_first);
  }
  return sql + " ORDER BY " + std::string(oldest_first);
}

}  // namespace gravitas::daemon::store
