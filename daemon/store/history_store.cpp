#include "daemon/store/history_store.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "daemon/report/calibration_json.hpp"
#include "daemon/store/schema.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::store {

namespace {

using estimator::JointResult;
using estimator::JointStatus;
using nlohmann::json;

constexpr double kSecondsPerDay = 86400.0;

// The per-joint columns, in the order the INSERT binds them and read_joint() reads them.
constexpr const char* kJointColumns =
    "status, reason, gain_deg_per_v, offset_deg, gain_ci95_low_deg_per_v, "
    "gain_ci95_high_deg_per_v, offset_ci95_low_deg, offset_ci95_high_deg, converged_after_s, "
    "gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m, viscous_friction_n_m_s_per_rad, "
    "polynomial_json, torque_residual_rms_n_m, max_current_fraction, true_gain_deg_per_v, "
    "true_offset_deg, reversal_distortion, cause";
constexpr int kJointColumnCount = 20;

// Schema version that added each column after version 1 (older files read it as NULL).
constexpr int kReversalDistortionVersion = 4;
constexpr int kGravityModelVersion = 5;
constexpr int kFailureCauseVersion = 6;  // also re-baseline marks and cleared reasons

/// kJointColumns as a SELECT list for a file of `schema_version`, each prefixed with `alias.`
/// (none when empty); columns the file predates are read as NULL.
std::string joint_columns_for_read(int schema_version, const std::string& alias) {
  std::string out;
  std::string columns = kJointColumns;
  std::size_t start = 0;
  while (start < columns.size()) {
    auto end = columns.find(',', start);
    if (end == std::string::npos) {
      end = columns.size();
    }
    auto name = columns.substr(start, end - start);
    name.erase(0, name.find_first_not_of(' '));
    if (!out.empty()) {
      out += ", ";
    }
    if ((name == "reversal_distortion" && schema_version < kReversalDistortionVersion) ||
        (name == "cause" && schema_version < kFailureCauseVersion)) {
      out += "NULL";
    } else {
      out += alias.empty() ? name : alias + "." + name;
    }
    start = end + 1;
  }
  return out;
}

std::string numbers_json(const std::vector<double>& values) {
  json array = json::array();
  for (const double value : values) {
    array.push_back(std::isfinite(value) ? json(value) : json(nullptr));
  }
  return array.dump();
}

std::vector<double> parse_numbers(const std::string& text, const Connection& connection,
                                  const std::string& what) {
  const json array = json::parse(text, nullptr, false);
  if (!array.is_array()) {
    throw StoreError("history database " + connection.path().string() + ": " + what +
                         " is not a JSON array (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  std::vector<double> values;
  values.reserve(array.size());
  for (const auto& value : array) {
    values.push_back(value.is_number() ? value.get<double>() : estimator::kNotAvailable);
  }
  return values;
}

json parse_json_column(const std::string& text, const Connection& connection,
                       const std::string& what) {
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded()) {
    throw StoreError("history database " + connection.path().string() + ": " + what +
                         " is not valid JSON (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  return value;
}

/// A verdict's hypotheses column: an array of {"kind": string, "confidence": number} objects.
std::vector<FaultHypothesis> read_hypotheses(const std::string& text, const Connection& connection,
                                             const std::string& what) {
  const json array = parse_json_column(text, connection, what);
  const auto damaged = [&] {
    return StoreError("history database " + connection.path().string() + ": " + what +
                          " is not an array of {kind, confidence} objects (the file was edited "
                          "or is corrupt)",
                      SQLITE_CORRUPT);
  };
  if (!array.is_array()) {
    throw damaged();
  }
  std::vector<FaultHypothesis> hypotheses;
  for (const auto& hypothesis : array) {
    if (!hypothesis.is_object()) {
      throw damaged();
    }
    const auto kind = hypothesis.find("kind");
    const auto confidence = hypothesis.find("confidence");
    if ((kind != hypothesis.end() && !kind->is_string()) ||
        (confidence != hypothesis.end() && !confidence->is_number())) {
      throw damaged();
    }
    hypotheses.push_back({kind != hypothesis.end() ? kind->get<std::string>() : std::string(),
                          confidence != hypothesis.end() ? confidence->get<double>() : 0.0});
  }
  return hypotheses;
}

JointStatus read_status(const std::string& text, const Connection& connection) {
  try {
    return estimator::parse_joint_status(text);
  } catch (const std::invalid_argument& error) {
    throw StoreError("history database " + connection.path().string() + ": " + error.what(),
                     SQLITE_CORRUPT);
  }
}

Severity read_severity(const std::string& text, const Connection& connection) {
  try {
    return parse_severity(text);
  } catch (const std::invalid_argument& error) {
    throw StoreError("history database " + connection.path().string() + ": " + error.what(),
                     SQLITE_CORRUPT);
  }
}

/// Binds the kJointColumns of `joint` starting at parameter `first`.
void bind_joint(Statement& statement, int first, const JointResult& joint) {
  int i = first;
  statement.bind(i++, estimator::joint_status_name(joint.status));
  statement.bind(i++, joint.reason);
  statement.bind(i++, joint.gain_deg_per_v);
  statement.bind(i++, joint.offset_deg);
  statement.bind(i++, joint.gain_ci95_deg_per_v[0]);
  statement.bind(i++, joint.gain_ci95_deg_per_v[1]);
  statement.bind(i++, joint.offset_ci95_deg[0]);
  statement.bind(i++, joint.offset_ci95_deg[1]);
  statement.bind(i++, joint.converged_after_s);
  statement.bind(i++, joint.gravity_moment_n_m);
  statement.bind(i++, joint.inertia_kg_m2);
  statement.bind(i++, joint.coulomb_friction_n_m);
  statement.bind(i++, joint.viscous_friction_n_m_s_per_rad);
  statement.bind(i++, numbers_json(joint.polynomial));
  statement.bind(i++, joint.torque_residual_rms_n_m);
  statement.bind(i++, joint.max_current_fraction);
  statement.bind(i++, joint.true_gain_deg_per_v);
  statement.bind(i++, joint.true_offset_deg);
  statement.bind(i++, joint.reversal_distortion);
  statement.bind(i++, std::string(estimator::to_string(joint.cause)));
}

/// Reads the kJointColumns starting at column `first`.
JointResult read_joint(const Statement& row, int first, int joint_number,
                       const Connection& connection) {
  JointResult joint;
  joint.joint = joint_number;
  int i = first;
  joint.status = read_status(row.column_text(i++), connection);
  joint.reason = row.column_text(i++);
  joint.gain_deg_per_v = row.column_double(i++);
  joint.offset_deg = row.column_double(i++);
  joint.gain_ci95_deg_per_v[0] = row.column_double(i++);
  joint.gain_ci95_deg_per_v[1] = row.column_double(i++);
  joint.offset_ci95_deg[0] = row.column_double(i++);
  joint.offset_ci95_deg[1] = row.column_double(i++);
  joint.converged_after_s = row.column_double(i++);
  joint.gravity_moment_n_m = row.column_double(i++);
  joint.inertia_kg_m2 = row.column_double(i++);
  joint.coulomb_friction_n_m = row.column_double(i++);
  joint.viscous_friction_n_m_s_per_rad = row.column_double(i++);
  joint.polynomial = parse_numbers(row.column_text(i++), connection,
                                   "polynomial of joint " + std::to_string(joint_number));
  joint.torque_residual_rms_n_m = row.column_double(i++);
  joint.max_current_fraction = row.column_double(i++);
  joint.true_gain_deg_per_v = row.column_double(i++);
  joint.true_offset_deg = row.column_double(i++);
  joint.reversal_distortion = row.column_double(i++);
  // Rows written before the cause was stored read NULL: no cause recorded.
  const std::string cause = row.column_text(i++);
  if (!cause.empty()) {
    const auto parsed = estimator::failure_cause_from_string(cause);
    if (!parsed) {
      throw StoreError("history database " + connection.path().string() +
                           ": unknown failure cause '" + cause + "' of joint " +
                           std::to_string(joint_number),
                       SQLITE_CORRUPT);
    }
    joint.cause = *parsed;
  }
  return joint;
}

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

std::string hex(std::int64_t value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "0x%08llx",
                static_cast<unsigned long long>(static_cast<std::uint32_t>(value)));
  return buffer;
}

/// Checks that the file is a gravitas history (or empty) and not newer than this binary.
/// Returns its schema version, 0 for an empty file.
int inspect(const Connection& connection, bool writer) {
  const std::string where = "history database " + connection.path().string();
  const auto application_id =
      connection.query_int("PRAGMA application_id", "reading the file header");
  const auto version = connection.query_int("PRAGMA user_version", "reading the schema version");
  const auto objects =
      connection.query_int("SELECT count(*) FROM sqlite_schema", "reading the schema");
  if (application_id != kApplicationId) {
    if (application_id == 0 && version == 0 && objects == 0) {
      if (!writer) {
        throw StoreError(where + " is empty: gravitasd has not written to it yet; check --db", 0);
      }
      return 0;
    }
    throw StoreError(where + " is a SQLite database but not a gravitas history (application_id " +
                         hex(application_id) + ", schema version " + std::to_string(version) +
                         ", " + std::to_string(objects) +
                         " schema objects); refusing to touch it: check --db / GRAVITAS_DB",
                     0);
  }
  if (version > kSchemaVersion) {
    throw StoreError(where + " has schema version " + std::to_string(version) +
                         ", newer than this gravitas understands (" +
                         std::to_string(kSchemaVersion) +
                         "); upgrade gravitas, or use another --db. The file was not changed.",
                     0);
  }
  if (version < 1 && !writer) {
    throw StoreError(where + " has no schema yet: gravitasd has not initialised it", 0);
  }
  return static_cast<int>(version);
}

void check_path(const std::filesystem::path& path, bool must_exist) {
  const std::string where = "history database " + path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw StoreError(where + " is a directory; give the path of the database file", 0);
  }
  if (must_exist) {
    if (!std::filesystem::exists(path, error)) {
      throw StoreError(where +
                           " does not exist: has gravitasd run yet? Point to the database with "
                           "--db PATH or GRAVITAS_DB",
                       SQLITE_CANTOPEN);
    }
    return;
  }
  const auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, error)) {
    throw StoreError(where + ": directory " + parent.string() +
                         " does not exist; create it or choose another path",
                     SQLITE_CANTOPEN);
  }
}

/// A read-only connection to a WAL database needs its -shm file, or the right to create it.
/// gravitasd keeps the side files (SQLITE_FCNTL_PERSIST_WAL); this catches files written
/// otherwise, with a message instead of SQLite's "attempt to write a readonly database".
void check_wal_side_files(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  char header[20] = {};
  if (!file.read(header, sizeof header)) {
    return;  // too short to be WAL; inspect() reports what it is
  }
  const bool wal = header[18] == 2 && header[19] == 2;
  const auto shm = path.string() + "-shm";
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (wal && !std::filesystem::exists(shm) && access(parent.c_str(), W_OK) != 0) {
    throw StoreError("history database " + path.string() + " is in WAL mode but " + shm +
                         " is missing and " + parent.string() +
                         " is not writable for you: run gravitas as the daemon's user, or let "
                         "gravitasd open the file once (it keeps its -wal/-shm files)",
                     SQLITE_CANTOPEN);
  }
}

}  // namespace

HistoryStore::HistoryStore(Connection connection, bool read_only, int schema_version,
                           StoreOptions options)
    : connection_(std::move(connection)),
      read_only_(read_only),
      schema_version_(schema_version),
      options_(options) {}

HistoryStore::HistoryStore(HistoryStore&&) noexcept = default;
HistoryStore& HistoryStore::operator=(HistoryStore&&) noexcept = default;
HistoryStore::~HistoryStore() = default;

HistoryStore HistoryStore::open_writer(const std::filesystem::path& path,
                                       const StoreOptions& options) {
  check_path(path, false);
  Connection connection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite3_busy_timeout(connection.handle(), static_cast<int>(options.busy_timeout.count()));
  const int version = inspect(connection, true);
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
  return HistoryStore(std::move(connection), false, kSchemaVersion, options);
}

HistoryStore HistoryStore::open_reader(const std::filesystem::path& path,
                                       const StoreOptions& options) {
  check_path(path, true);
  check_wal_side_files(path);
  Connection connection(path, SQLITE_OPEN_READONLY);
  sqlite3_busy_timeout(connection.handle(), static_cast<int>(options.busy_timeout.count()));
  connection.execute("PRAGMA query_only = ON", "making the connection read-only");
  const int version = inspect(connection, false);
  return HistoryStore(std::move(connection), true, version, options);
}

void HistoryStore::require_writable(const char* what) const {
  if (read_only_) {
    throw StoreError(
        "history database " + path().string() + " is open read-only; cannot do " + what,
        SQLITE_READONLY);
  }
}

std::optional<std::int64_t> HistoryStore::find_device_ref(const std::string& device_id) const {
  Statement find(connection_, "SELECT id FROM devices WHERE device_id = ?1");
  find.bind(1, device_id);
  if (find.step()) {
    return find.column_int64(0);
  }
  return std::nullopt;
}

std::int64_t HistoryStore::device_ref(const std::string& device_id, const std::string& model,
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

void HistoryStore::register_device(const DeviceRecord& device) {
  require_writable("registering a device");
  if (device.device_id.empty() || device.model.empty()) {
    throw std::invalid_argument("history store: a device needs an id and a model");
  }
  require_finite(device.first_seen_unix_s, "first_seen_unix_s");
  in_transaction(
      [&] { (void)device_ref(device.device_id, device.model, device.first_seen_unix_s); });
}

RunId HistoryStore::begin_run(const RunInfo& run) {
  require_writable("recording a daemon run");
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

void HistoryStore::end_run(RunId run, double ended_unix_s) {
  require_writable("recording a daemon run");
  require_finite(ended_unix_s, "run end");
  Statement update(connection_, "UPDATE daemon_runs SET ended_unix_s = ?1 WHERE id = ?2");
  update.bind(1, ended_unix_s).bind(2, run).run();
  if (connection_.changes() == 0) {
    throw StoreError(
        "history database " + path().string() + ": no daemon run " + std::to_string(run), 0);
  }
}

void HistoryStore::insert_trace(CycleId cycle, const std::vector<estimator::TracePoint>& trace,
                                std::int64_t& stored) {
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
  stored = seq;
}

CycleId HistoryStore::insert_cycle(const CycleRecord& record) {
  require_writable("storing a cycle");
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
                    "trace_point_count, gravity_model_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
                    "?8, ?9, ?10, ?11, 0, ?12)");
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
        .bind(11, static_cast<std::int64_t>(result.joints.size()))
        .bind(12, report::gravity_model_to_json(result.gravity_model).dump());
    cycle.run();
    const CycleId id = connection_.last_insert_rowid();

    // Four context columns, then kJointColumns: one placeholder each.
    std::string placeholders = "?1";
    for (int p = 2; p <= 4 + kJointColumnCount; ++p) placeholders += ", ?" + std::to_string(p);
    Statement joint(connection_, std::string("INSERT INTO joint_results(device_ref, joint, "
                                             "started_unix_s, cycle_ref, ") +
                                     kJointColumns + ") VALUES (" + placeholders + ")");
    for (const auto& result_joint : result.joints) {
      joint.bind(1, device).bind(2, result_joint.joint).bind(3, record.started_unix_s).bind(4, id);
      bind_joint(joint, 5, result_joint);
      joint.run();
      joint.reset();
    }
    std::int64_t stored = 0;
    insert_trace(id, result.trace, stored);
    Statement count(connection_, "UPDATE cycles SET trace_point_count = ?1 WHERE id = ?2");
    count.bind(1, stored).bind(2, id).run();
    return id;
  });
}

VerdictId HistoryStore::insert_verdict(const HealthVerdict& verdict) {
  require_writable("storing a verdict");
  require_finite(verdict.time_unix_s, "verdict time");
  if (verdict.joint < 0) {
    throw std::invalid_argument("history store: verdict joint must be >= 0 (0 = device)");
  }
  json hypotheses = json::array();
  for (const auto& hypothesis : verdict.hypotheses) {
    require_confidence(hypothesis.confidence);
    hypotheses.push_back({{"kind", hypothesis.kind}, {"confidence", hypothesis.confidence}});
  }
  const auto device = find_device_ref(verdict.device_id);
  if (!device) {
    throw std::invalid_argument("history store: unknown device '" + verdict.device_id +
                                "'; store a cycle or register the device first");
  }
  Statement insert(connection_,
                   "INSERT INTO health_verdicts(device_ref, cycle_ref, time_unix_s, joint, "
                   "severity, hypotheses_json, evidence_json, trend_json, message) VALUES (?1, "
                   "?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  insert.bind(1, *device)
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

FaultId HistoryStore::open_fault(const FaultEvent& event) {
  require_writable("opening a fault event");
  require_finite(event.opened_unix_s, "fault opening time");
  require_confidence(event.confidence);
  if (event.joint < 0 || event.kind.empty()) {
    throw std::invalid_argument("history store: a fault event needs a kind and a joint >= 0");
  }
  const auto device = find_device_ref(event.device_id);
  if (!device) {
    throw std::invalid_argument("history store: unknown device '" + event.device_id +
                                "'; store a cycle or register the device first");
  }
  Statement insert(connection_,
                   "INSERT INTO fault_events(device_ref, joint, kind, severity, confidence, "
                   "evidence_json, opened_unix_s, opened_cycle_ref, escalated_unix_s, "
                   "cleared_unix_s, cleared_cycle_ref) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
                   "?9, ?10, ?11)");
  insert.bind(1, *device)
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

void HistoryStore::escalate_fault(FaultId fault, Severity severity, double time_unix_s,
                                  double confidence, const json& evidence) {
  require_writable("escalating a fault event");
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

void HistoryStore::clear_fault(FaultId fault, double time_unix_s, std::optional<CycleId> cycle) {
  require_writable("clearing a fault event");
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

RetentionReport HistoryStore::apply_retention(const RetentionPolicy& policy, double now_unix_s,
                                              const std::atomic<bool>* cancel) {
  require_writable("applying retention");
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
  // Each loop below is one batch per transaction, so the write lock is held only briefly.
  if (policy.cycle_max_age_days) {
    const double cutoff = now_unix_s - *policy.cycle_max_age_days * kSecondsPerDay;
    for (;;) {
      const auto deleted = in_transaction([&] {
        Statement remove(connection_,
                         "DELETE FROM cycles WHERE id IN (SELECT id FROM cycles WHERE "
                         "started_unix_s < ?1 ORDER BY started_unix_s LIMIT ?2)");
        remove.bind(1, cutoff).bind(2, policy.batch_size).run();
        return connection_.changes();
      });
      report.cycles_deleted += deleted;
      ++report.batches;
      if (deleted < policy.batch_size || !pause()) {
        break;
      }
    }
  }
  if (policy.trace_max_age_days) {
    const double cutoff = now_unix_s - *policy.trace_max_age_days * kSecondsPerDay;
    for (;;) {
      const auto dropped = in_transaction([&] {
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
      report.traces_dropped += dropped;
      ++report.batches;
      if (dropped < policy.batch_size || !pause()) {
        break;
      }
    }
  }
  if (policy.verdict_max_age_days) {
    const double cutoff = now_unix_s - *policy.verdict_max_age_days * kSecondsPerDay;
    for (;;) {
      const auto deleted = in_transaction([&] {
        Statement remove(connection_,
                         "DELETE FROM health_verdicts WHERE id IN (SELECT id FROM "
                         "health_verdicts WHERE time_unix_s < ?1 ORDER BY time_unix_s LIMIT ?2)");
        remove.bind(1, cutoff).bind(2, policy.batch_size * 10).run();
        return connection_.changes();
      });
      report.verdicts_deleted += deleted;
      ++report.batches;
      if (deleted < policy.batch_size * 10 || !pause()) {
        break;
      }
    }
  }
  return report;
}

void HistoryStore::optimize() {
  require_writable("optimizing");
  connection_.execute("PRAGMA optimize", "optimizing");
}

std::vector<DeviceRecord> HistoryStore::devices() const {
  Statement select(connection_,
                   "SELECT device_id, model, first_seen_unix_s FROM devices ORDER BY device_id");
  std::vector<DeviceRecord> devices;
  while (select.step()) {
    devices.push_back({select.column_text(0), select.column_text(1), select.column_double(2)});
  }
  return devices;
}

std::int64_t HistoryStore::cycle_count() const {
  return connection_.query_int("SELECT count(*) FROM cycles", "counting cycles");
}

void HistoryStore::for_each_history_row(const HistoryFilter& filter,
                                        const std::function<void(const HistoryRow&)>& visit) const {
  // With a joint the clustered primary key (device, joint, time) serves the time range
  // directly; without one the cycles' time index drives and each cycle's joints are looked up.
  std::string sql =
      "SELECT r.cycle_ref, d.device_id, d.model, r.started_unix_s AS t_, c.status, c.method, "
      "r.joint AS j_, " +
      joint_columns_for_read(schema_version_, "r") + ", r.device_ref AS dref_ ";
  std::string where;
  const auto add = [&](const std::string& condition) {
    where += where.empty() ? " WHERE " : " AND ";
    where += condition;
  };
  if (filter.joint) {
    sql +=
        "FROM joint_results r JOIN cycles c ON c.id = r.cycle_ref "
        "JOIN devices d ON d.id = r.device_ref";
    add(filter.device_id ? "r.device_ref IN (SELECT id FROM devices WHERE device_id = :device)"
                         : "r.device_ref IN (SELECT id FROM devices)");
    add("r.joint = :joint");
    if (filter.since_unix_s) add("r.started_unix_s >= :since");
    if (filter.until_unix_s) add("r.started_unix_s <= :until");
  } else {
    sql +=
        "FROM cycles c JOIN joint_results r ON r.cycle_ref = c.id "
        "JOIN devices d ON d.id = c.device_ref";
    if (filter.device_id) add("c.device_ref = (SELECT id FROM devices WHERE device_id = :device)");
    if (filter.since_unix_s) add("c.started_unix_s >= :since");
    if (filter.until_unix_s) add("c.started_unix_s <= :until");
  }
  if (filter.status) add("r.status = :status");
  sql += where;
  if (filter.limit) {
    sql = "SELECT * FROM (" + sql + " ORDER BY t_ DESC, dref_ DESC, j_ DESC LIMIT :limit) " +
          "ORDER BY t_, dref_, j_";
  } else {
    sql += " ORDER BY t_, dref_, j_";
  }
  Statement select(connection_, sql);
  if (const int i = select.parameter_index(":device")) select.bind(i, *filter.device_id);
  if (const int i = select.parameter_index(":joint")) select.bind(i, *filter.joint);
  if (const int i = select.parameter_index(":since")) select.bind(i, *filter.since_unix_s);
  if (const int i = select.parameter_index(":until")) select.bind(i, *filter.until_unix_s);
  if (const int i = select.parameter_index(":status")) {
    select.bind(i, estimator::joint_status_name(*filter.status));
  }
  if (const int i = select.parameter_index(":limit")) select.bind(i, *filter.limit);
  HistoryRow row;
  while (select.step()) {
    row.cycle = select.column_int64(0);
    row.device_id = select.column_text(1);
    row.model = select.column_text(2);
    row.started_unix_s = select.column_double(3);
    row.cycle_status = select.column_text(4);
    row.method = select.column_text(5);
    row.result = read_joint(select, 7, select.column_int(6), connection_);
    visit(row);
  }
}

std::vector<HistoryRow> HistoryStore::history(const HistoryFilter& filter) const {
  std::vector<HistoryRow> rows;
  for_each_history_row(filter, [&](const HistoryRow& row) { rows.push_back(row); });
  return rows;
}

std::optional<StoredCycle> HistoryStore::cycle(CycleId id, bool with_trace) const {
  Statement select(
      connection_,
      "SELECT d.device_id, d.model, c.started_unix_s, c.ended_unix_s, c.run_ref, "
      "c.seed, c.method, c.status, c.sim_time_s, c.wall_time_s, c.settings_json, "
      "c.trace_dropped, " +
          std::string(schema_version_ >= kGravityModelVersion ? "c.gravity_model_json" : "'[]'") +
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

  Statement joints(connection_, "SELECT joint, " + joint_columns_for_read(schema_version_, "") +
                                    " FROM joint_results WHERE cycle_ref = ?1 ORDER BY joint");
  joints.bind(1, id);
  while (joints.step()) {
    cycle.result.joints.push_back(read_joint(joints, 1, joints.column_int(0), connection_));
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

std::vector<FaultEvent> HistoryStore::faults(const FaultFilter& filter) const {
  if (schema_version_ < 2) {
    return {};
  }
  std::string sql =
      "SELECT f.id, d.device_id, f.joint, f.kind, f.severity, f.confidence, f.evidence_json, "
      "f.opened_unix_s, f.opened_cycle_ref, f.escalated_unix_s, f.cleared_unix_s, "
      "f.cleared_cycle_ref, " +
      std::string(schema_version_ >= kFailureCauseVersion ? "COALESCE(f.cleared_reason, '')"
                                                          : "''") +
      " FROM fault_events f JOIN devices d ON d.id = f.device_ref";
  std::string where;
  const auto add = [&](const std::string& condition) {
    where += where.empty() ? " WHERE " : " AND ";
    where += condition;
  };
  if (filter.device_id) add("d.device_id = :device");
  if (filter.joint) add("f.joint = :joint");
  if (filter.kind) add("f.kind = :kind");
  if (filter.open_only) add("f.cleared_unix_s IS NULL");
  if (filter.since_unix_s) add("f.opened_unix_s >= :since");
  if (filter.until_unix_s) add("f.opened_unix_s <= :until");
  Statement select(connection_, sql + where + " ORDER BY f.opened_unix_s, f.id");
  if (const int i = select.parameter_index(":device")) select.bind(i, *filter.device_id);
  if (const int i = select.parameter_index(":joint")) select.bind(i, *filter.joint);
  if (const int i = select.parameter_index(":kind")) select.bind(i, *filter.kind);
  if (const int i = select.parameter_index(":since")) select.bind(i, *filter.since_unix_s);
  if (const int i = select.parameter_index(":until")) select.bind(i, *filter.until_unix_s);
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

std::vector<HealthVerdict> HistoryStore::verdicts(const VerdictFilter& filter) const {
  if (schema_version_ < 2) {
    return {};
  }
  std::string sql =
      "SELECT v.id, d.device_id, v.cycle_ref, v.time_unix_s, v.joint, v.severity, "
      "v.hypotheses_json, v.evidence_json, v.trend_json, v.message FROM health_verdicts v JOIN "
      "devices d ON d.id = v.device_ref";
  std::string where;
  const auto add = [&](const std::string& condition) {
    where += where.empty() ? " WHERE " : " AND ";
    where += condition;
  };
  if (filter.device_id) add("d.device_id = :device");
  if (filter.joint) add("v.joint = :joint");
  if (filter.cycle) add("v.cycle_ref = :cycle");
  if (filter.since_unix_s) add("v.time_unix_s >= :since");
  if (filter.until_unix_s) add("v.time_unix_s <= :until");
  sql += where;
  if (filter.limit) {
    sql = "SELECT * FROM (" + sql + " ORDER BY v.time_unix_s DESC, v.id DESC LIMIT :limit) " +
          "ORDER BY time_unix_s, id";
  } else {
    sql += " ORDER BY v.time_unix_s, v.id";
  }
  Statement select(connection_, sql);
  if (const int i = select.parameter_index(":device")) select.bind(i, *filter.device_id);
  if (const int i = select.parameter_index(":joint")) select.bind(i, *filter.joint);
  if (const int i = select.parameter_index(":cycle")) select.bind(i, *filter.cycle);
  if (const int i = select.parameter_index(":since")) select.bind(i, *filter.since_unix_s);
  if (const int i = select.parameter_index(":until")) select.bind(i, *filter.until_unix_s);
  if (const int i = select.parameter_index(":limit")) select.bind(i, *filter.limit);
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

std::vector<DriftTrend> HistoryStore::drift(const DriftRequest& request) const {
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

std::string HistoryStore::integrity_check() const {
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
