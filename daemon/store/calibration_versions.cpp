#include "daemon/store/calibration_versions.hpp"

#include <sqlite3.h>

#include <stdexcept>
#include <utility>

#include "daemon/report/calibration_json.hpp"
#include "daemon/store/json_columns.hpp"
#include "daemon/store/store_error.hpp"
#include "daemon/time/unix_time.hpp"

namespace gravitas::daemon::store {

namespace {

using time::unix_ns;
using time::unix_seconds;

std::int64_t device_key(const HistoryReader& store, const std::string& device_id,
                        const char* what) {
  Statement find(store.connection(), "SELECT id FROM devices WHERE device_id = ?1");
  find.bind(1, device_id);
  if (!find.step()) {
    throw std::invalid_argument(std::string(what) + ": device '" + device_id +
                                "' has no history in " + store.path().string());
  }
  return find.column_int64(0);
}

void insert_handover(const Connection& c, std::int64_t device,
                     const calibration::Handover& handover) {
  Statement insert(c,
                   "INSERT INTO calibration_handovers (device_ref, version, handed_unix_s, "
                   "activation, applied, reason) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  insert.bind(1, device)
      .bind(2, static_cast<std::int64_t>(handover.version))
      .bind(3, unix_seconds(handover.handed_ns))
      .bind(4, calibration::to_string(handover.activation))
      .bind(5, calibration::to_string(handover.applied))
      .bind(6, handover.reason)
      .run();
}

constexpr const char* kVersionColumns =
    "d.device_id, v.version, v.model, v.cycle, v.calibrated_unix_s, v.values_json "
    "FROM calibration_versions v JOIN devices d ON d.id = v.device_ref";

calibration::Version read_version(const Statement& row, const HistoryReader& store) {
  calibration::Version v;
  v.device_id = row.column_text(0);
  v.version = static_cast<std::uint64_t>(row.column_int64(1));
  v.model = row.column_text(2);
  v.cycle = static_cast<std::uint64_t>(row.column_int64(3));
  v.calibrated_ns = unix_ns(row.column_double(4));
  const std::string what =
      "calibration version " + std::to_string(v.version) + " of " + v.device_id;
  try {
    v.values = report::calibration_from_json(
        parse_json_column(row.column_text(5), store.connection(), what));
  } catch (const std::invalid_argument& e) {
    throw StoreError("history database " + store.path().string() + ": " + what + ": " + e.what() +
                         " (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  return v;
}

calibration::Handover read_handover(const Statement& row, const HistoryReader& store) {
  calibration::Handover h;
  h.device_id = row.column_text(0);
  h.version = static_cast<std::uint64_t>(row.column_int64(1));
  h.handed_ns = unix_ns(row.column_double(2));
  const auto activation = calibration::parse_activation(row.column_text(3));
  const auto applied = calibration::parse_apply_status(row.column_text(4));
  if (!activation || !applied) {
    throw StoreError("history database " + store.path().string() + ": a hand-over of " +
                         h.device_id + " holds an unknown activation or apply status",
                     SQLITE_CORRUPT);
  }
  h.activation = *activation;
  h.applied = *applied;
  h.reason = row.column_text(5);
  return h;
}

constexpr const char* kHandoverColumns =
    "d.device_id, h.version, h.handed_unix_s, h.activation, h.applied, h.reason "
    "FROM calibration_handovers h JOIN devices d ON d.id = h.device_ref";

// Every row of `sql` (one parameter: the device id) read by `read`; none before version 10.
template <typename Read>
auto rows_of(const HistoryReader& store, const std::string& device_id, const std::string& sql,
             Read read) {
  std::vector<decltype(read(std::declval<const Statement&>(), store))> out;
  if (store.schema_version() < kCalibrationVersionsVersion) return out;
  Statement select(store.connection(), sql);
  select.bind(1, device_id);
  while (select.step()) {
    out.push_back(read(select, store));
  }
  return out;
}

}  // namespace

void record_version(HistoryWriter& store, const calibration::Version& version,
                    const calibration::Handover& handover) {
  if (version.version == 0 || handover.version != version.version ||
      handover.device_id != version.device_id) {
    throw std::invalid_argument("calibration version " + std::to_string(version.version) + " of " +
                                version.device_id +
                                ": a version is 1-based and recorded with its own hand-over");
  }
  store.in_transaction([&] {
    const Connection& c = store.connection();
    const std::int64_t device = device_key(store, version.device_id, "calibration version");
    if (const std::uint64_t last = last_version(store, version.device_id);
        version.version <= last) {
      throw std::invalid_argument("calibration version " + std::to_string(version.version) +
                                  " of " + version.device_id + " is not newer than the last (" +
                                  std::to_string(last) + ")");
    }
    Statement cycle(c, "SELECT id FROM cycles WHERE device_ref = ?1 AND started_unix_s = ?2");
    cycle.bind(1, device).bind(2, unix_seconds(version.calibrated_ns));
    const std::optional<std::int64_t> cycle_ref =
        cycle.step() ? std::optional<std::int64_t>(cycle.column_int64(0)) : std::nullopt;
    report::JsonOptions options;
    options.include_trace = false;
    Statement insert(c,
                     "INSERT INTO calibration_versions (device_ref, version, cycle_ref, cycle, "
                     "calibrated_unix_s, model, values_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    insert.bind(1, device)
        .bind(2, static_cast<std::int64_t>(version.version))
        .bind(3, cycle_ref)
        .bind(4, static_cast<std::int64_t>(version.cycle))
        .bind(5, unix_seconds(version.calibrated_ns))
        .bind(6, version.model)
        .bind(7, report::to_json(version.values, options).dump())
        .run();
    insert_handover(c, device, handover);
  });
}

void record_handover(HistoryWriter& store, const calibration::Handover& handover) {
  store.in_transaction([&] {
    const std::int64_t device = device_key(store, handover.device_id, "calibration hand-over");
    if (!calibration_version(store, handover.device_id, handover.version)) {
      throw std::invalid_argument("calibration hand-over: " + handover.device_id +
                                  " has no version " + std::to_string(handover.version));
    }
    insert_handover(store.connection(), device, handover);
  });
}

std::vector<calibration::Version> calibration_versions(const HistoryReader& store,
                                                       const std::string& device_id) {
  return rows_of(
      store, device_id,
      std::string("SELECT ") + kVersionColumns + " WHERE d.device_id = ?1 ORDER BY v.version",
      read_version);
}

std::optional<calibration::Version> calibration_version(const HistoryReader& store,
                                                        const std::string& device_id,
                                                        std::uint64_t version,
                                                        std::uint64_t before) {
  if (store.schema_version() < kCalibrationVersionsVersion) return std::nullopt;
  Statement select(store.connection(),
                   std::string("SELECT ") + kVersionColumns +
                       " WHERE d.device_id = ?1 AND (?2 = 0 AND v.version < ?3 OR v.version = ?2)"
                       " ORDER BY v.version DESC LIMIT 1");
  select.bind(1, device_id)
      .bind(2, static_cast<std::int64_t>(version))
      .bind(3, static_cast<std::int64_t>(before));
  if (!select.step()) return std::nullopt;
  return read_version(select, store);
}

std::vector<calibration::Handover> calibration_handovers(const HistoryReader& store,
                                                         const std::string& device_id) {
  return rows_of(store, device_id,
                 std::string("SELECT ") + kHandoverColumns +
                     " WHERE ?1 = '' OR d.device_id = ?1 ORDER BY h.handed_unix_s, h.id",
                 read_handover);
}

std::optional<calibration::Active> active_calibration(const HistoryReader& store,
                                                      const std::string& device_id) {
  if (store.schema_version() < kCalibrationVersionsVersion) return std::nullopt;
  Statement select(store.connection(), std::string("SELECT ") + kHandoverColumns +
                                           " WHERE d.device_id = ?1 AND h.applied <> 'failed' "
                                           "ORDER BY h.handed_unix_s DESC, h.id DESC LIMIT 1");
  select.bind(1, device_id);
  if (!select.step()) return std::nullopt;
  calibration::Active active;
  active.handover = read_handover(select, store);
  auto version = calibration_version(store, device_id, active.handover.version);
  if (!version) {
    throw StoreError("history database " + store.path().string() + ": " + device_id +
                         " was handed version " + std::to_string(active.handover.version) +
                         ", which is not recorded (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  active.calibration = std::move(*version);
  return active;
}

std::uint64_t last_version(const HistoryReader& store, const std::string& device_id) {
  if (store.schema_version() < kCalibrationVersionsVersion) return 0;
  Statement select(store.connection(),
                   "SELECT COALESCE(MAX(v.version), 0) FROM calibration_versions v "
                   "JOIN devices d ON d.id = v.device_ref WHERE d.device_id = ?1");
  select.bind(1, device_id);
  return select.step() ? static_cast<std::uint64_t>(select.column_int64(0)) : 0;
}

}  // namespace gravitas::daemon::store
