#include "daemon/store/history_writer.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "daemon/report/calibration_json.hpp"
#include "daemon/report/check_json.hpp"
#include "daemon/store/history_file.hpp"
#include "daemon/store/joint_columns.hpp"
#include "daemon/store/json_columns.hpp"
#include "daemon/store/schema.hpp"

namespace gravitas::daemon::store {

namespace {

using nlohmann::json;

constexpr double kSecondsPerDay = 86400.0;

/// Indices of the trace points kept: at most `limit` per (phase, joint) series, evenly spread and
/// always including the series' first and last point, in the original order.
std::vector<std::size_t> downsample(const std::vector<estimator::TracePoint>& trace, int limit) {
  std::vector<std::size_t> kept;
  if (limit <= 0) {
    kept.resize(trace.size());
    for (std::size_t i = 0; i < trace.size(); ++i) {
      kept[i] = i;
    }
    return kept;
  }
  std::map<std::pair<std::string, int>, std::vector<std::size_t>> series;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    series[{trace[i].phase, trace[i].joint}].push_back(i);
  }
  const auto cap = static_cast<std::size_t>(limit);
  for (const auto& [key, indices] : series) {
    if (indices.size() <= cap) {
      kept.insert(kept.end(), indices.begin(), indices.end());
      continue;
    }
    if (cap == 1) {
      kept.push_back(indices.back());
      continue;
    }
    const double stride = static_cast<double>(indices.size() - 1) / static_cast<double>(cap - 1);
    for (std::size_t k = 0; k < cap; ++k) {
      kept.push_back(
          indices[static_cast<std::size_t>(std::lround(stride * static_cast<double>(k)))]);
    }
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("history store: ") + what + " is not a finite time");
  }
}

void require_confidence(double confidence) {
  if (!std::isfinite(confidence) || confidence < 0.0 || confidence > 1.0) {
    throw std::invalid_argument("history store: confidence " + std::to_string(confidence) +
                                " is outside [0, 1]");
  }
}

}  // namespace

HistoryWriter::HistoryWriter(Connection connection, StoreOptions options)
    : HistoryReader(std::move(connection), false, kSchemaVersion, options) {}

HistoryWriter HistoryWriter::open_writer(const std::filesystem::path& path,
                                         const StoreOptions& options) {
  check_path(path, false);
  Connection connection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite3_busy_timeout(connection.handle(), static_cast<int>(options.busy_timeout.count()));
  const int version = inspect_history(connection, true);
  const auto mode = connection.query_text("PRAGMA journal_mode = WAL", "enabling WAL");
  if (mode != "wal") {
    throw StoreError("history database " + path.string() + ": cannot enable WAL (journal mode " +
                         "stays '" + mode + "'); use a local file system",
                     0);
  }
  // FULL: the WAL is fsync'ed at every commit, so a committed cycle survives power loss, not
  // only a process crash (NORMAL would only guarantee the latter). One fsync per cycle is cheap.
  connection.execute("PRAGMA synchronous = FULL", "setting synchronous");
  connection.execute("PRAGMA foreign_keys = ON", "enabling foreign keys");
  connection.execute("PRAGMA journal_size_limit = 67108864", "limiting the WAL size");
  // Keep the -wal and -shm files when the daemon closes the database: a reader without write
  // access to the directory (an operator running `gravitas history`) can only open a WAL
  // database whose side files already exist.
  int persist = 1;
  sqlite3_file_control(connection.handle(), "main", SQLITE_FCNTL_PERSIST_WAL, &persist);
  if (version < kSchemaVersion) {
    migrate(connection, kSchemaVersion);
  }
  return HistoryWriter(std::move(connection), options);
}

std::int64_t HistoryWriter::known_device_ref(const std::string& device_id) const {
  Statement find(connection_, "SELECT id FROM devices WHERE device_id = ?1");
  find.bind(1, device_id);
  if (!find.step()) {
    throw std::invalid_argument("history store: unknown device '" + device_id +
                                "'; store a cycle or register the device first");
  }
  return find.column_int64(0);
}

std::int64_t HistoryWriter::device_ref(const std::string& device_id, const std::string& model,
                                       double seen_unix_s) {
  Statement find(connection_, "SELECT id, model FROM devices WHERE device_id = ?1");
  find.bind(1, device_id);
  if (find.step()) {
    if (find.column_text(1) != model) {
      throw StoreError("history database " + path().string() + ": device '" + device_id +
                           "' is recorded as model '" + find.column_text(1) + "', not '" + model +
                           "'; give each device its own id",
                       SQLITE_CONSTRAINT);
    }
    return find.column_int64(0);
  }
  Statement insert(connection_,
                   "INSERT INTO devices(device_id, model, first_seen_unix_s) VALUES (?1, ?2, ?3)");
  insert.bind(1, device_id).bind(2, model).bind(3, seen_unix_s).run();
  return connection_.last_insert_rowid();
}

void HistoryWriter::register_device(const DeviceRecord& device) {
  if (device.device_id.empty() || device.model.empty()) {
    throw std::invalid_argument("history store: a device needs an id and a model");
  }
  require_finite(device.first_seen_unix_s, "first_seen_unix_s");
  in_transaction(
      [&] { (void)device_ref(device.device_id, device.model, device.first_seen_unix_s); });
}

RunId HistoryWriter::begin_run(const RunInfo& run) {
  require_finite(run.started_unix_s, "run start");
  Statement insert(connection_,
                   "INSERT INTO daemon_runs(started_unix_s, software_version, hostname, pid, "
                   "config_json) VALUES (?1, ?2, ?3, ?4, ?5)");
  insert.bind(1, run.started_unix_s)
      .bind(2, run.software_version)
      .bind(3, run.hostname)
      .bind(4, run.pid)
      .bind(5, run.config.dump())
      .run();
  return connection_.last_insert_rowid();
}

void HistoryWriter::end_run(RunId run, double ended_unix_s) {
  require_finite(ended_unix_s, "run end");
  Statement update(connection_, "UPDATE daemon_runs SET ended_unix_s = ?1 WHERE id = ?2");
  update.bind(1, ended_unix_s).bind(2, run).run();
  if (connection_.changes() == 0) {
    throw StoreError(
        "history database " + path().string() + ": no daemon run " + std::to_string(run), 0);
  }
}

std::int64_t HistoryWriter::insert_trace(CycleId cycle,
                                         const std::vector<estimator::TracePoint>& trace) {
  const auto kept = downsample(trace, options_.max_trace_points_per_series);
  Statement insert(connection_,
                   "INSERT INTO trace_points(cycle_ref, seq, time_s, joint, phase, "
                   "parameters_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  std::int64_t seq = 0;
  for (const auto index : kept) {
    const auto& point = trace[index];
    insert.bind(1, cycle)
        .bind(2, seq++)
        .bind(3, point.time_s)
        .bind(4, point.joint)
        .bind(5, point.phase)
        .bind(6, numbers_json(point.parameters));
    insert.run();
    insert.reset();
  }
  return seq;
}

CycleId HistoryWriter::insert_cycle(const CycleRecord& record) {
  const auto& result = record.result;
  const std::string device_id = record.device_id.empty() ? result.device : record.device_id;
  if (device_id.empty() || result.device.empty()) {
    throw std::invalid_argument("history store: a cycle needs a device model (result.device)");
  }
  require_finite(record.started_unix_s, "cycle start");
  require_finite(record.ended_unix_s, "cycle end");
  if (record.ended_unix_s < record.started_unix_s) {
    throw std::invalid_argument("history store: cycle ends before it starts");
  }
  std::set<int> joints;
  for (const auto& joint : result.joints) {
    if (joint.joint < 1 || !joints.insert(joint.joint).second) {
      throw std::invalid_argument(
          "history store: joint numbers must be 1-based and distinct (got " +
          std::to_string(joint.joint) + ")");
    }
  }
  for (const auto& point : result.trace) {
    if (!std::isfinite(point.time_s)) {
      throw std::invalid_argument("history store: a trace point has a non-finite time");
    }
  }
  return in_transaction([&] {
    const auto device = device_ref(device_id, result.device, record.started_unix_s);
    Statement cycle(connection_,
                    "INSERT INTO cycles(device_ref, run_ref, started_unix_s, ended_unix_s, seed, "
                    "method, status, sim_time_s, wall_time_s, settings_json, joint_count, "
                    "trace_point_count, gravity_model_json, kind, check_json, pace_json, "
                    "interruption, interruption_reason, interrupted_at_s) VALUES (?1, ?2, ?3, ?4, "
                    "?5, ?6, ?7, ?8, ?9, ?10, ?11, 0, ?12, ?13, ?14, ?15, ?16, ?17, ?18)");
    cycle.bind(1, device)
        .bind(2, record.run)
        .bind(3, record.started_unix_s)
        .bind(4, record.ended_unix_s)
        // SQLite integers are signed: a seed >= 2^63 is stored as its two's complement.
        .bind(5, static_cast<std::int64_t>(result.seed))
        .bind(6, result.method)
        .bind(7, result.status)
        .bind(8, result.sim_time_s)
        .bind(9, result.wall_time_s)
        .bind(10, record.settings.dump())
        .bind(11, static_cast<std::int64_t>(record.check ? record.check->joints.size()
                                                         : result.joints.size()))
        .bind(12, report::gravity_model_to_json(result.gravity_model).dump())
        .bind(13, estimator::to_string(record.check ? CycleKind::kCheck : CycleKind::kCalibration));
    if (record.check) {
      cycle.bind(14, report::to_json(*record.check).at("joints").dump());
    } else {
      cycle.bind_null(14);
    }
    if (record.pace.is_object()) {
      cycle.bind(15, record.pace.dump());
    } else {
      cycle.bind_null(15);
    }
    if (result.interrupted) {
      cycle.bind(16, estimator::to_string(result.interruption))
          .bind(17, result.interruption_reason)
          .bind(18, result.interrupted_at_s);
    } else {
      cycle.bind_null(16).bind_null(17).bind_null(18);
    }
    cycle.run();
    const CycleId id = connection_.last_insert_rowid();

    Statement joint(connection_, joint_insert_sql());
    // An interrupted calibration estimated nothing: no joint rows for trends and drift to see.
    for (const auto& result_joint : result.joints) {
      if (result.interrupted) break;
      joint.bind(1, device).bind(2, result_joint.joint).bind(3, record.started_unix_s).bind(4, id);
      bind_joint_columns(joint, 5, result_joint);
      joint.run();
      joint.reset();
    }
    const std::int64_t stored = insert_trace(id, result.trace);
    Statement count(connection_, "UPDATE cycles SET trace_point_count = ?1 WHERE id = ?2");
    count.bind(1, stored).bind(2, id).run();
    return id;
  });
}

VerdictId HistoryWriter::insert_verdict(const HealthVerdict& verdict) {
  require_finite(verdict.time_unix_s, "verdict time");
  if (verdict.joint < 0) {
    throw std::invalid_argument("history store: verdict joint must be >= 0 (0 = device)");
  }
  json hypotheses = json::array();
  for (const auto& hypothesis : verdict.hypotheses) {
    require_confidence(hypothesis.confidence);
    hypotheses.push_back({{"kind", hypothesis.kind}, {"confidence", hypothesis.confidence}});
  }
  const std::int64_t device = known_device_ref(verdict.device_id);
  Statement insert(connection_,
                   "INSERT INTO health_verdicts(device_ref, cycle_ref, time_unix_s, joint, "
                   "severity, hypotheses_json, evidence_json, trend_json, message) VALUES (?1, "
                   "?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  insert.bind(1, device)
      .bind(2, verdict.cycle)
      .bind(3, verdict.time_unix_s)
      .bind(4, verdict.joint)
      .bind(5, severity_name(verdict.severity))
      .bind(6, hypotheses.dump())
      .bind(7, verdict.evidence.dump())
      .bind(8, verdict.trend.dump())
      .bind(9, verdict.message)
      .run();
  return connection_.last_insert_rowid();
}

FaultId HistoryWriter::open_fault(const FaultEvent& event) {
  require_finite(event.opened_unix_s, "fault opening time");
  require_confidence(event.confidence);
  if (event.joint < 0 || event.kind.empty()) {
    throw std::invalid_argument("history store: a fault event needs a kind and a joint >= 0");
  }
  const std::int64_t device = known_device_ref(event.device_id);
  Statement insert(connection_,
                   "INSERT INTO fault_events(device_ref, joint, kind, severity, confidence, "
                   "evidence_json, opened_unix_s, opened_cycle_ref, escalated_unix_s, "
                   "cleared_unix_s, cleared_cycle_ref) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
                   "?9, ?10, ?11)");
  insert.bind(1, device)
      .bind(2, event.joint)
      .bind(3, event.kind)
      .bind(4, severity_name(event.severity))
      .bind(5, event.confidence)
      .bind(6, event.evidence.dump())
      .bind(7, event.opened_unix_s)
      .bind(8, event.opened_cycle)
      .bind(9, event.escalated_unix_s)
      .bind(10, event.cleared_unix_s)
      .bind(11, event.cleared_cycle)
      .run();
  return connection_.last_insert_rowid();
}

void HistoryWriter::escalate_fault(FaultId fault, Severity severity, double time_unix_s,
                                   double confidence, const json& evidence) {
  require_finite(time_unix_s, "escalation time");
  require_confidence(confidence);
  Statement update(connection_,
                   "UPDATE fault_events SET severity = ?1, confidence = ?2, evidence_json = ?3, "
                   "escalated_unix_s = ?4 WHERE id = ?5 AND cleared_unix_s IS NULL");
  update.bind(1, severity_name(severity))
      .bind(2, confidence)
      .bind(3, evidence.dump())
      .bind(4, time_unix_s)
      .bind(5, fault)
      .run();
  if (connection_.changes() == 0) {
    throw StoreError("history database " + path().string() + ": fault event " +
                         std::to_string(fault) + " does not exist or is already cleared",
                     0);
  }
}

void HistoryWriter::clear_fault(FaultId fault, double time_unix_s, std::optional<CycleId> cycle) {
  require_finite(time_unix_s, "clearing time");
  Statement update(connection_,
                   "UPDATE fault_events SET cleared_unix_s = ?1, cleared_cycle_ref = ?2 WHERE id "
                   "= ?3 AND cleared_unix_s IS NULL");
  update.bind(1, time_unix_s).bind(2, cycle).bind(3, fault).run();
  if (connection_.changes() == 0) {
    throw StoreError("history database " + path().string() + ": fault event " +
                         std::to_string(fault) + " does not exist or is already cleared",
                     0);
  }
}

RetentionReport HistoryWriter::apply_retention(const RetentionPolicy& policy, double now_unix_s,
                                               const std::atomic<bool>* cancel) {
  validate(policy);
  require_finite(now_unix_s, "retention time");
  RetentionReport report;
  // Returns false when the owner asked to stop; the work done so far is committed.
  const auto pause = [&] {
    if (policy.pause_between_batches.count() > 0) {
      std::this_thread::sleep_for(policy.pause_between_batches);
    }
    return cancel == nullptr || !cancel->load();
  };
  // Runs `batch` (one transaction, returning the rows it handled) until a batch handles fewer
  // than `size` rows or the owner asks to stop, so the write lock is held only briefly.
  const auto in_batches = [&](std::int64_t size, const auto& batch) {
    std::int64_t total = 0;
    for (;;) {
      const std::int64_t handled = in_transaction(batch);
      total += handled;
      ++report.batches;
      if (handled < size || !pause()) {
        return total;
      }
    }
  };
  if (policy.cycle_max_age_days) {
    const double cutoff = now_unix_s - *policy.cycle_max_age_days * kSecondsPerDay;
    report.cycles_deleted += in_batches(policy.batch_size, [&] {
      Statement remove(connection_,
                       "DELETE FROM cycles WHERE id IN (SELECT id FROM cycles WHERE "
                       "started_unix_s < ?1 ORDER BY started_unix_s LIMIT ?2)");
      remove.bind(1, cutoff).bind(2, policy.batch_size).run();
      return connection_.changes();
    });
  }
  if (policy.trace_max_age_days) {
    const double cutoff = now_unix_s - *policy.trace_max_age_days * kSecondsPerDay;
    report.traces_dropped += in_batches(policy.batch_size, [&] {
      Statement select(connection_,
                       "SELECT id FROM cycles WHERE trace_dropped = 0 AND started_unix_s < ?1 "
                       "ORDER BY started_unix_s LIMIT ?2");
      select.bind(1, cutoff).bind(2, policy.batch_size);
      std::vector<CycleId> ids;
      while (select.step()) {
        ids.push_back(select.column_int64(0));
      }
      Statement remove(connection_, "DELETE FROM trace_points WHERE cycle_ref = ?1");
      Statement mark(connection_, "UPDATE cycles SET trace_dropped = 1 WHERE id = ?1");
      for (const auto id : ids) {
        remove.bind(1, id).run();
        report.trace_points_deleted += connection_.changes();
        remove.reset();
        mark.bind(1, id).run();
        mark.reset();
      }
      return static_cast<std::int64_t>(ids.size());
    });
  }
  if (policy.verdict_max_age_days) {
    const double cutoff = now_unix_s - *policy.verdict_max_age_days * kSecondsPerDay;
    const std::int64_t size = policy.batch_size * 10;
    report.verdicts_deleted += in_batches(size, [&] {
      Statement remove(connection_,
                       "DELETE FROM health_verdicts WHERE id IN (SELECT id FROM "
                       "health_verdicts WHERE time_unix_s < ?1 ORDER BY time_unix_s LIMIT ?2)");
      remove.bind(1, cutoff).bind(2, size).run();
      return connection_.changes();
    });
  }
  return report;
}

void HistoryWriter::optimize() { connection_.execute("PRAGMA optimize", "optimizing"); }

}  // namespace gravitas::daemon::store
