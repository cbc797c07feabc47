#pragma once
// What "a cycle is whole" means in a stored file, shared by the crash tests: every cycle has all
// its joint rows and all its trace points (unless retention dropped the trace), and, for a
// daemon's cycle, one verdict per joint.

#include <cstdint>
#include <string>

#include "daemon/store/connection.hpp"

namespace gravitas::test {

/// Cycles of the file that are not whole. `with_verdicts`: the daemon stores one health
/// verdict per joint in the cycle's transaction; the store writer alone stores none.
inline std::int64_t torn_cycle_count(const daemon::store::Connection& db, bool with_verdicts) {
  std::string sql =
      "SELECT count(*) FROM cycles c WHERE c.joint_count != (SELECT count(*) FROM joint_results "
      "r WHERE r.cycle_ref = c.id) OR (c.trace_dropped = 0 AND (c.trace_point_count = 0 OR "
      "c.trace_point_count != (SELECT count(*) FROM trace_points t WHERE t.cycle_ref = c.id)))";
  if (with_verdicts) {
    sql += " OR c.joint_count != (SELECT count(*) FROM health_verdicts v WHERE v.cycle_ref = c.id)";
  }
  return db.query_int(sql, "counting torn cycles");
}

}  // namespace gravitas::test
