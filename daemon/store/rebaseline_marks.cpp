#include "daemon/store/rebaseline_marks.hpp"

#include <cmath>
#include <stdexcept>

#include "daemon/store/store_error.hpp"

namespace gravitas::daemon::store {

int record_rebaseline(HistoryWriter& store, const RebaselineMark& mark) {
  if (mark.joint < 0) {
    throw std::invalid_argument("re-baseline: joint " + std::to_string(mark.joint) +
                                " (1-based, or 0 for every joint)");
  }
  if (!std::isfinite(mark.time_unix_s)) {
    throw std::invalid_argument("re-baseline: the time is not finite");
  }
  return store.in_transaction([&] {
    const Connection& c = store.connection();
    Statement find(c, "SELECT id FROM devices WHERE device_id = ?1");
    find.bind(1, mark.device_id);
    if (!find.step()) {
      throw std::invalid_argument("re-baseline: device '" + mark.device_id +
                                  "' has no history in " + store.path().string());
    }
    const std::int64_t device = find.column_int64(0);
    Statement insert(c,
                     "INSERT INTO rebaseline_marks (device_ref, joint, time_unix_s, reason) "
                     "VALUES (?1, ?2, ?3, ?4)");
    insert.bind(1, device).bind(2, mark.joint).bind(3, mark.time_unix_s).bind(4, mark.reason).run();
    Statement clear(c,
                    "UPDATE fault_events SET cleared_unix_s = ?1, cleared_reason = ?2 "
                    "WHERE device_ref = ?3 AND cleared_unix_s IS NULL AND (?4 = 0 OR joint = ?4)");
    clear.bind(1, mark.time_unix_s)
        .bind(2, "rebaseline: " + mark.reason)
        .bind(3, device)
        .bind(4, mark.joint)
        .run();
    return static_cast<int>(c.changes());
  });
}

std::vector<RebaselineMark> rebaseline_marks(const HistoryReader& store,
                                             const std::string& device_id) {
  if (store.schema_version() < kRebaselineVersion) return {};
  Statement select(store.connection(),
                   "SELECT d.device_id, m.joint, m.time_unix_s, m.reason FROM rebaseline_marks m "
                   "JOIN devices d ON d.id = m.device_ref WHERE ?1 = '' OR d.device_id = ?1 "
                   "ORDER BY m.time_unix_s, m.id");
  select.bind(1, device_id);
  std::vector<RebaselineMark> out;
  while (select.step()) {
    out.push_back({select.column_text(0), select.column_int(1), select.column_double(2),
                   select.column_text(3)});
  }
  return out;
}

std::optional<std::string> cleared_reason(const HistoryReader& store, FaultId fault) {
  if (store.schema_version() < kRebaselineVersion) return std::nullopt;
  Statement select(
      store.connection(),
      "SELECT cleared_reason IS NOT NULL, cleared_reason FROM fault_events WHERE id = ?1");
  select.bind(1, fault);
  if (!select.step() || select.column_int(0) == 0) return std::nullopt;
  return select.column_text(1);
}

}  // namespace gravitas::daemon::store
