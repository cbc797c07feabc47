#include "daemon/store/history_reader.hpp"

#include <sqlite3.h>

#include <iterator>
#include <limits>
#include <stdexcept>
#include <utility>

#include "daemon/report/calibration_json.hpp"
#include "daemon/store/history_file.hpp"
#include "daemon/store/joint_columns.hpp"
#include "daemon/store/json_columns.hpp"
#include "daemon/store/where_clause.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::store {

namespace {

// Schema versions that added what the reader must do without in an older file.
constexpr int kDiagnosticsVersion = 2;    // health_verdicts and fault_events
constexpr int kGravityModelVersion = 5;   // cycles.gravity_model_json
constexpr int kClearedReasonVersion = 6;  // fault_events.cleared_reason
constexpr int kCycleKindVersion = 7;      // cycles.kind, cycles.check_json
constexpr int kPaceVersion = 8;           // cycles.pace_json
constexpr int kInterruptionVersion = 9;   // cycles.interruption, _reason, interrupted_at_s

Severity read_severity(const std::string& text, const Connection& connection) {
  try {
    return parse_severity(text);
  } catch (const std::invalid_argument& error) {
    throw StoreError("history database " + connection.path().string() + ": " + error.what(),
                     SQLITE_CORRUPT);
  }
}

}  // namespace

HistoryReader::HistoryReader(Connection connection, bool read_only, int schema_version,
                             StoreOptions options)
    : connection_(std::move(connection)),
      read_only_(read_only),
      schema_version_(schema_version),
      options_(options) {}

HistoryReader::HistoryReader(HistoryReader&&) noexcept = default;
HistoryReader& HistoryReader::operator=(HistoryReader&&) noexcept = default;
HistoryReader::~HistoryReader() = default;

HistoryReader HistoryReader::open_reader(const std::filesystem::path& path,
                                         const StoreOptions& options) {
  check_path(path, true);
  check_wal_side_files(path);
  Connection connection(path, SQLITE_OPEN_READONLY);
  sqlite3_busy_timeout(connection.handle(), static_cast<int>(options.busy_timeout.count()));
  connection.execute("PRAGMA query_only = ON", "making the connection read-only");
  const int version = inspect_history(connection, false);
  return HistoryReader(std::move(connection), true, version, options);
}

std::vector<DeviceRecord> HistoryReader::devices() const {
  Statement select(connection_,
                   "SELECT device_id, model, first_seen_unix_s FROM devices ORDER BY device_id");
  std::vector<DeviceRecord> devices;
  while (select.step()) {
    devices.push_back({select.column_text(0), select.column_text(1), select.column_double(2)});
  }
  return devices;
}

std::int64_t HistoryReader::cycle_count() const {
  return connection_.query_int("SELECT count(*) FROM cycles", "counting cycles");
}

void HistoryReader::for_each_history_row(
    const HistoryFilter& filter, const std::function<void(const HistoryRow&)>& visit) const {
  // With a joint the clustered primary key (device, joint, time) serves the time range
  // directly; without one the cycles' time index drives and each cycle's joints are looked up.
  std::string sql =
      "SELECT r.cycle_ref, d.device_id, d.model, r.started_unix_s AS t_, c.status, c.method, "
      "r.joint AS j_, " +
      joint_select_list(schema_version_, "r") + ", r.device_ref AS dref_ ";
  WhereClause where;
  if (filter.joint) {
    sql +=
        "FROM joint_results r JOIN cycles c ON c.id = r.cycle_ref "
        "JOIN devices d ON d.id = r.device_ref";
    where
        .add(filter.device_id ? "r.device_ref IN (SELECT id FROM devices WHERE device_id = :device)"
                              : "r.device_ref IN (SELECT id FROM devices)")
        .add("r.joint = :joint")
        .add_if(filter.since_unix_s.has_value(), "r.started_unix_s >= :since")
        .add_if(filter.until_unix_s.has_value(), "r.started_unix_s <= :until");
  } else {
    sql +=
        "FROM cycles c JOIN joint_results r ON r.cycle_ref = c.id "
        "JOIN devices d ON d.id = c.device_ref";
    where
        .add_if(filter.device_id.has_value(),
                "c.device_ref = (SELECT id FROM devices WHERE device_id = :device)")
        .add_if(filter.since_unix_s.has_value(), "c.started_unix_s >= :since")
        .add_if(filter.until_unix_s.has_value(), "c.started_unix_s <= :until");
  }
  where.add_if(filter.status.has_value(), "r.status = :status");
  Statement select(
      connection_,
      newest_rows_oldest_first(sql + where.sql(), filter.limit.has_value(),
                               "t_ DESC, dref_ DESC, j_ DESC", "t_, dref_, j_", "t_, dref_, j_"));
  bind_device_joint_time(select, filter);
  if (filter.status) {
    bind_if_used(select, ":status", std::optional(estimator::joint_status_name(*filter.status)));
  }
  bind_if_used(select, ":limit", filter.limit);
  HistoryRow row;
  while (select.step()) {
    row.cycle = select.column_int64(0);
    row.device_id = select.column_text(1);
    row.model = select.column_text(2);
    row.started_unix_s = select.column_double(3);
    row.cycle_status = select.column_text(4);
    row.method = select.column_text(5);
    row.result = read_joint_columns(select, 7, select.column_int(6), connection_);
    visit(row);
  }
}

std::vector<HistoryRow> HistoryReader::history(const HistoryFilter& filter) const {
  std::vector<HistoryRow> rows;
  for_each_history_row(filter, [&](const HistoryRow& row) { rows.push_back(row); });
  return rows;
}

std::optional<StoredCycle> HistoryReader::cycle(CycleId id, bool with_trace) const {
  Statement select(
      connection_,
      "SELECT d.device_id, d.model, c.started_unix_s, c.ended_unix_s, c.run_ref, "
      "c.seed, c.method, c.status, c.sim_time_s, c.wall_time_s, c.settings_json, "
      "c.trace_dropped, " +
          std::string(schema_version_ >= kGravityModelVersion ? "c.gravity_model_json" : "'[]'") +
          (schema_version_ >= kCycleKindVersion ? ", c.kind, c.check_json"
                                                : ", 'calibration', NULL") +
          (schema_version_ >= kPaceVersion ? ", c.pace_json" : ", NULL") +
          (schema_version_ >= kInterruptionVersion
               ? ", c.interruption, c.interruption_reason, c.interrupted_at_s"
               : ", NULL, NULL, NULL") +
          " FROM cycles c JOIN devices d ON d.id = c.device_ref WHERE c.id = ?1");
  select.bind(1, id);
  if (!select.step()) {
    return std::nullopt;
  }
  StoredCycle cycle;
  cycle.id = id;
  cycle.device_id = select.column_text(0);
  cycle.result.device = select.column_text(1);
  cycle.started_unix_s = select.column_double(2);
  cycle.ended_unix_s = select.column_double(3);
  cycle.run = select.column_optional_int64(4);
  cycle.result.seed = static_cast<std::uint64_t>(select.column_int64(5));
  cycle.result.method = select.column_text(6);
  cycle.result.status = select.column_text(7);
  cycle.result.sim_time_s = select.column_double(8);
  cycle.result.wall_time_s = select.column_double(9);
  cycle.settings = parse_json_column(select.column_text(10), connection_,
                                     "settings of cycle " + std::to_string(id));
  cycle.trace_dropped = select.column_int(11) != 0;
  const std::string gravity_what = "gravity model of cycle " + std::to_string(id);
  try {
    cycle.result.gravity_model = report::gravity_model_from_json(
        parse_json_column(select.column_text(12), connection_, gravity_what), gravity_what);
  } catch (const std::invalid_argument& error) {
    throw StoreError("history database " + connection_.path().string() + ": " + error.what() +
                         " (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }

  const std::string kind = select.column_text(13);
  if (kind == estimator::to_string(CycleKind::kCheck)) {
    cycle.kind = CycleKind::kCheck;
    cycle.check_joints = parse_json_column(select.column_text(14), connection_,
                                           "check of cycle " + std::to_string(id));
  } else if (kind != estimator::to_string(CycleKind::kCalibration)) {
    throw StoreError("history database " + connection_.path().string() + ": cycle " +
                         std::to_string(id) + " has kind '" + kind +
                         "' (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }

  if (!select.column_is_null(15)) {
    cycle.pace = parse_json_column(select.column_text(15), connection_,
                                   "pace figures of cycle " + std::to_string(id));
  }
  if (!select.column_is_null(16)) {
    const std::string interruption = select.column_text(16);
    const auto parsed = estimator::parse_interruption(interruption);
    if (!parsed || *parsed == estimator::Interruption::kNone) {
      throw StoreError("history database " + connection_.path().string() + ": cycle " +
                           std::to_string(id) + " has interruption '" + interruption +
                           "' (the file was edited or is corrupt)",
                       SQLITE_CORRUPT);
    }
    cycle.result.interrupted = true;
    cycle.result.interruption = *parsed;
    cycle.result.interruption_reason = select.column_text(17);
    cycle.result.interrupted_at_s = select.column_double(18);
  }

  Statement joints(connection_, "SELECT joint, " + joint_select_list(schema_version_, "") +
                                    " FROM joint_results WHERE cycle_ref = ?1 ORDER BY joint");
  joints.bind(1, id);
  while (joints.step()) {
    cycle.result.joints.push_back(read_joint_columns(joints, 1, joints.column_int(0), connection_));
  }
  if (with_trace) {
    Statement trace(connection_,
                    "SELECT time_s, joint, phase, parameters_json FROM trace_points WHERE "
                    "cycle_ref = ?1 ORDER BY seq");
    trace.bind(1, id);
    while (trace.step()) {
      estimator::TracePoint point;
      point.time_s = trace.column_double(0);
      point.joint = trace.column_int(1);
      point.phase = trace.column_text(2);
      point.parameters =
          parse_numbers(trace.column_text(3), connection_, "trace of cycle " + std::to_string(id));
      cycle.result.trace.push_back(std::move(point));
    }
  }
  return cycle;
}

std::vector<FaultEvent> HistoryReader::faults(const FaultFilter& filter) const {
  if (schema_version_ < kDiagnosticsVersion) {
    return {};
  }
  std::string sql =
      "SELECT f.id, d.device_id, f.joint, f.kind, f.severity, f.confidence, f.evidence_json, "
      "f.opened_unix_s, f.opened_cycle_ref, f.escalated_unix_s, f.cleared_unix_s, "
      "f.cleared_cycle_ref, " +
      std::string(schema_version_ >= kClearedReasonVersion ? "COALESCE(f.cleared_reason, '')"
                                                           : "''") +
      " FROM fault_events f JOIN devices d ON d.id = f.device_ref";
  WhereClause where;
  where.add_if(filter.device_id.has_value(), "d.device_id = :device")
      .add_if(filter.joint.has_value(), "f.joint = :joint")
      .add_if(filter.kind.has_value(), "f.kind = :kind")
      .add_if(filter.open_only, "f.cleared_unix_s IS NULL")
      .add_if(filter.since_unix_s.has_value(), "f.opened_unix_s >= :since")
      .add_if(filter.until_unix_s.has_value(), "f.opened_unix_s <= :until");
  Statement select(connection_, sql + where.sql() + " ORDER BY f.opened_unix_s, f.id");
  bind_device_joint_time(select, filter);
  bind_if_used(select, ":kind", filter.kind);
  std::vector<FaultEvent> events;
  while (select.step()) {
    FaultEvent event;
    event.id = select.column_int64(0);
    event.device_id = select.column_text(1);
    event.joint = select.column_int(2);
    event.kind = select.column_text(3);
    event.severity = read_severity(select.column_text(4), connection_);
    event.confidence = select.column_double(5);
    event.evidence = parse_json_column(select.column_text(6), connection_,
                                       "evidence of fault " + std::to_string(event.id));
    event.opened_unix_s = select.column_double(7);
    event.opened_cycle = select.column_optional_int64(8);
    event.escalated_unix_s = select.column_optional_double(9);
    event.cleared_unix_s = select.column_optional_double(10);
    event.cleared_cycle = select.column_optional_int64(11);
    event.cleared_reason = select.column_text(12);
    events.push_back(std::move(event));
  }
  return events;
}

std::vector<HealthVerdict> HistoryReader::verdicts(const VerdictFilter& filter) const {
  if (schema_version_ < kDiagnosticsVersion) {
    return {};
  }
  std::string sql =
      "SELECT v.id, d.device_id, v.cycle_ref, v.time_unix_s, v.joint, v.severity, "
      "v.hypotheses_json, v.evidence_json, v.trend_json, v.message FROM health_verdicts v JOIN "
      "devices d ON d.id = v.device_ref";
  WhereClause where;
  where.add_if(filter.device_id.has_value(), "d.device_id = :device")
      .add_if(filter.joint.has_value(), "v.joint = :joint")
      .add_if(filter.cycle.has_value(), "v.cycle_ref = :cycle")
      .add_if(filter.since_unix_s.has_value(), "v.time_unix_s >= :since")
      .add_if(filter.until_unix_s.has_value(), "v.time_unix_s <= :until");
  Statement select(connection_,
                   newest_rows_oldest_first(sql + where.sql(), filter.limit.has_value(),
                                            "v.time_unix_s DESC, v.id DESC", "time_unix_s, id",
                                            "v.time_unix_s, v.id"));
  bind_device_joint_time(select, filter);
  bind_if_used(select, ":cycle", filter.cycle);
  bind_if_used(select, ":limit", filter.limit);
  std::vector<HealthVerdict> verdicts;
  while (select.step()) {
    HealthVerdict verdict;
    verdict.id = select.column_int64(0);
    verdict.device_id = select.column_text(1);
    verdict.cycle = select.column_optional_int64(2);
    verdict.time_unix_s = select.column_double(3);
    verdict.joint = select.column_int(4);
    verdict.severity = read_severity(select.column_text(5), connection_);
    const std::string what = "verdict " + std::to_string(verdict.id);
    verdict.hypotheses = read_hypotheses(select.column_text(6), connection_, what + " hypotheses");
    verdict.evidence = parse_json_column(select.column_text(7), connection_, what + " evidence");
    verdict.trend = parse_json_column(select.column_text(8), connection_, what + " trend");
    verdict.message = select.column_text(9);
    verdicts.push_back(std::move(verdict));
  }
  return verdicts;
}

std::vector<DriftTrend> HistoryReader::drift(const DriftRequest& request) const {
  const std::vector<DriftParameter> parameters =
      request.parameters.empty() ? std::vector<DriftParameter>(std::begin(kAllDriftParameters),
                                                               std::end(kAllDriftParameters))
                                 : request.parameters;
  std::vector<std::pair<std::int64_t, std::string>> devices;
  {
    Statement select(connection_, request.device_id
                                      ? "SELECT id, device_id FROM devices WHERE device_id = ?1"
                                      : "SELECT id, device_id FROM devices ORDER BY device_id");
    if (request.device_id) {
      select.bind(1, *request.device_id);
    }
    while (select.step()) {
      devices.emplace_back(select.column_int64(0), select.column_text(1));
    }
  }
  std::vector<DriftTrend> trends;
  Statement next_joint(connection_,
                       "SELECT joint FROM joint_results WHERE device_ref = ?1 AND joint > ?2 "
                       "ORDER BY joint LIMIT 1");
  Statement series(connection_,
                   "SELECT started_unix_s, cycle_ref, gain_deg_per_v, gain_ci95_low_deg_per_v, "
                   "gain_ci95_high_deg_per_v, offset_deg, offset_ci95_low_deg, "
                   "offset_ci95_high_deg, gravity_moment_n_m, inertia_kg_m2, "
                   "coulomb_friction_n_m, viscous_friction_n_m_s_per_rad, "
                   "torque_residual_rms_n_m FROM joint_results WHERE device_ref = ?1 AND joint = "
                   "?2 AND started_unix_s >= ?3 AND started_unix_s <= ?4 AND status = "
                   "'converged' ORDER BY started_unix_s");
  for (const auto& [ref, device_id] : devices) {
    std::vector<int> joints;
    if (request.joint) {
      joints.push_back(*request.joint);
    } else {
      int last = 0;
      for (;;) {
        next_joint.bind(1, ref).bind(2, last);
        const bool found = next_joint.step();
        if (found) {
          last = next_joint.column_int(0);
        }
        next_joint.reset();
        if (!found) {
          break;
        }
        joints.push_back(last);
      }
    }
    for (const int joint : joints) {
      std::vector<DriftAccumulator> accumulators;
      accumulators.reserve(parameters.size());
      for (const auto parameter : parameters) {
        accumulators.emplace_back(device_id, joint, parameter, request.settings);
      }
      series.bind(1, ref)
          .bind(2, joint)
          .bind(3, request.since_unix_s.value_or(std::numeric_limits<double>::lowest()))
          .bind(4, request.until_unix_s.value_or(std::numeric_limits<double>::max()));
      while (series.step()) {
        const double t = series.column_double(0);
        const CycleId cycle = series.column_int64(1);
        for (auto& accumulator : accumulators) {
          double value = estimator::kNotAvailable;
          double half = estimator::kNotAvailable;
          switch (accumulator.parameter()) {
            case DriftParameter::kGain:
              value = series.column_double(2);
              half = 0.5 * (series.column_double(4) - series.column_double(3));
              break;
            case DriftParameter::kOffset:
              value = series.column_double(5);
              half = 0.5 * (series.column_double(7) - series.column_double(6));
              break;
            case DriftParameter::kGravityMoment:
              value = series.column_double(8);
              break;
            case DriftParameter::kInertia:
              value = series.column_double(9);
              break;
            case DriftParameter::kCoulomb:
              value = series.column_double(10);
              break;
            case DriftParameter::kViscous:
              value = series.column_double(11);
              break;
            case DriftParameter::kResidual:
              value = series.column_double(12);
              break;
          }
          accumulator.add(t, value, half, cycle);
        }
      }
      series.reset();
      for (const auto& accumulator : accumulators) {
        trends.push_back(accumulator.finish());
      }
    }
  }
  return trends;
}

std::string HistoryReader::integrity_check() const {
  Statement check(connection_, "PRAGMA integrity_check");
  std::string out;
  while (check.step()) {
    if (!out.empty()) {
      out += '\n';
    }
    out += check.column_text(0);
  }
  return out;
}

}  // namespace gravitas::daemon::store
