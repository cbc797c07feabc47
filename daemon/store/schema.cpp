#include "daemon/store/schema.hpp"

#include <array>
#include <string>

#include "daemon/store/transaction.hpp"

namespace gravitas::daemon::store {

namespace {

// Version 1: devices, daemon runs, calibration cycles, per-joint results and parameter traces.
constexpr const char* kMigration1 = R"sql(
CREATE TABLE devices (
  id INTEGER PRIMARY KEY,
  device_id TEXT NOT NULL UNIQUE,
  model TEXT NOT NULL,
  first_seen_unix_s REAL NOT NULL
) STRICT;

CREATE TABLE daemon_runs (
  id INTEGER PRIMARY KEY,
  started_unix_s REAL NOT NULL,
  ended_unix_s REAL,
  software_version TEXT NOT NULL,
  hostname TEXT NOT NULL,
  pid INTEGER NOT NULL,
  config_json TEXT NOT NULL DEFAULT '{}'
) STRICT;

CREATE TABLE cycles (
  id INTEGER PRIMARY KEY,
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  run_ref INTEGER REFERENCES daemon_runs(id) ON DELETE SET NULL,
  started_unix_s REAL NOT NULL,
  ended_unix_s REAL NOT NULL,
  seed INTEGER NOT NULL,
  method TEXT NOT NULL,
  status TEXT NOT NULL,
  sim_time_s REAL,
  wall_time_s REAL,
  settings_json TEXT NOT NULL DEFAULT '{}',
  joint_count INTEGER NOT NULL,
  trace_point_count INTEGER NOT NULL,
  trace_dropped INTEGER NOT NULL DEFAULT 0 CHECK (trace_dropped IN (0, 1))
) STRICT;
CREATE INDEX cycles_by_device_time ON cycles(device_ref, started_unix_s);
CREATE INDEX cycles_by_time ON cycles(started_unix_s);
CREATE INDEX cycles_by_run ON cycles(run_ref);
CREATE INDEX cycles_with_trace ON cycles(started_unix_s) WHERE trace_dropped = 0;

CREATE TABLE joint_results (
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  joint INTEGER NOT NULL CHECK (joint >= 1),
  started_unix_s REAL NOT NULL,
  cycle_ref INTEGER NOT NULL REFERENCES cycles(id) ON DELETE CASCADE,
  status TEXT NOT NULL CHECK (status IN
    ('converged', 'not_converged', 'diverged', 'saturated', 'unobservable')),
  reason TEXT NOT NULL,
  gain_deg_per_v REAL,
  offset_deg REAL,
  gain_ci95_low_deg_per_v REAL,
  gain_ci95_high_deg_per_v REAL,
  offset_ci95_low_deg REAL,
  offset_ci95_high_deg REAL,
  converged_after_s REAL,
  gravity_moment_n_m REAL,
  inertia_kg_m2 REAL,
  coulomb_friction_n_m REAL,
  viscous_friction_n_m_s_per_rad REAL,
  polynomial_json TEXT NOT NULL,
  torque_residual_rms_n_m REAL,
  max_current_fraction REAL,
  true_gain_deg_per_v REAL,
  true_offset_deg REAL,
  PRIMARY KEY (device_ref, joint, started_unix_s, cycle_ref)
) STRICT, WITHOUT ROWID;
CREATE UNIQUE INDEX joint_results_by_cycle ON joint_results(cycle_ref, joint);

CREATE TABLE trace_points (
  cycle_ref INTEGER NOT NULL REFERENCES cycles(id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  time_s REAL NOT NULL,
  joint INTEGER NOT NULL,
  phase TEXT NOT NULL,
  parameters_json TEXT NOT NULL,
  PRIMARY KEY (cycle_ref, seq)
) STRICT, WITHOUT ROWID;
)sql";

// Version 2: health verdicts and fault events (diagnostics).
constexpr const char* kMigration2 = R"sql(
CREATE TABLE health_verdicts (
  id INTEGER PRIMARY KEY,
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  cycle_ref INTEGER REFERENCES cycles(id) ON DELETE SET NULL,
  time_unix_s REAL NOT NULL,
  joint INTEGER NOT NULL CHECK (joint >= 0),
  severity TEXT NOT NULL CHECK (severity IN ('OK', 'WARN', 'ERROR', 'STALE')),
  hypotheses_json TEXT NOT NULL DEFAULT '[]',
  evidence_json TEXT NOT NULL DEFAULT '{}',
  trend_json TEXT NOT NULL DEFAULT '{}',
  message TEXT NOT NULL DEFAULT ''
) STRICT;
CREATE INDEX health_verdicts_by_device_joint_time
  ON health_verdicts(device_ref, joint, time_unix_s);
CREATE INDEX health_verdicts_by_time ON health_verdicts(time_unix_s);
CREATE INDEX health_verdicts_by_cycle ON health_verdicts(cycle_ref);

CREATE TABLE fault_events (
  id INTEGER PRIMARY KEY,
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  joint INTEGER NOT NULL CHECK (joint >= 0),
  kind TEXT NOT NULL,
  severity TEXT NOT NULL CHECK (severity IN ('OK', 'WARN', 'ERROR', 'STALE')),
  confidence REAL NOT NULL CHECK (confidence >= 0.0 AND confidence <= 1.0),
  evidence_json TEXT NOT NULL DEFAULT '{}',
  opened_unix_s REAL NOT NULL,
  opened_cycle_ref INTEGER REFERENCES cycles(id) ON DELETE SET NULL,
  escalated_unix_s REAL,
  cleared_unix_s REAL,
  cleared_cycle_ref INTEGER REFERENCES cycles(id) ON DELETE SET NULL
) STRICT;
CREATE INDEX fault_events_by_device_joint_time ON fault_events(device_ref, joint, opened_unix_s);
CREATE INDEX fault_events_by_time ON fault_events(opened_unix_s);
CREATE INDEX fault_events_open ON fault_events(opened_unix_s) WHERE cleared_unix_s IS NULL;
CREATE INDEX fault_events_by_opened_cycle ON fault_events(opened_cycle_ref);
CREATE INDEX fault_events_by_cleared_cycle ON fault_events(cleared_cycle_ref);
)sql";

// Version 3: a covering index for trends. `gravitas drift` reads every converged result of a
// joint; this index holds just the trend columns with the converged rows of one joint
// contiguous in time order, about half the pages of the table itself.
constexpr const char* kMigration3 = R"sql(
CREATE INDEX joint_results_trend ON joint_results(
  device_ref, joint, status, started_unix_s,
  gain_deg_per_v, gain_ci95_low_deg_per_v, gain_ci95_high_deg_per_v,
  offset_deg, offset_ci95_low_deg, offset_ci95_high_deg,
  gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m, viscous_friction_n_m_s_per_rad,
  torque_residual_rms_n_m);
)sql";

// Version 4: the backlash probe's statistic (estimator reversal_probe). Rows written
// before it read NULL: the probe did not run.
constexpr const char* kMigration4 = R"sql(
ALTER TABLE joint_results ADD COLUMN reversal_distortion REAL;
)sql";

// Version 5: the gravity-compensation model of a cycle (estimator/gravity_compensation.hpp), as
// the JSON array of report::gravity_model_to_json. Cycles written before it read an empty model.
constexpr const char* kMigration5 = R"sql(
ALTER TABLE cycles ADD COLUMN gravity_model_json TEXT NOT NULL DEFAULT '[]';
)sql";

// Version 6: the self-test's failure cause as a type (estimator/failure_cause.hpp names; rows
// written before it read NULL: no cause recorded), and re-baseline marks (rebaseline_marks.hpp):
// an operator's repair or part swap, after which a device's or joint's diagnostics start a new
// baseline; the fault events a mark closes keep its reason.
constexpr const char* kMigration6 = R"sql(
ALTER TABLE joint_results ADD COLUMN cause TEXT;
CREATE TABLE rebaseline_marks (
  id INTEGER PRIMARY KEY,
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  joint INTEGER NOT NULL CHECK (joint >= 0),
  time_unix_s REAL NOT NULL,
  reason TEXT NOT NULL DEFAULT ''
) STRICT;
CREATE INDEX rebaseline_marks_by_device_time ON rebaseline_marks(device_ref, time_unix_s);
ALTER TABLE fault_events ADD COLUMN cleared_reason TEXT;
)sql";

// Version 7: the kind of a cycle, a full calibration or a quick check of the last one
// (estimator/quick_check.hpp), and a check's per-joint outcome as the JSON array "joints" of
// report::to_json(CheckResult). Cycles written before it are calibrations. A check has no
// joint_results rows, so trends and drift see calibrations only.
constexpr const char* kMigration7 = R"sql(
ALTER TABLE cycles ADD COLUMN kind TEXT NOT NULL DEFAULT 'calibration'
  CHECK (kind IN ('calibration', 'check'));
ALTER TABLE cycles ADD COLUMN check_json TEXT;
)sql";

// Version 8: the paced loop's figures of a cycle run against the wall clock (daemon/pace:
// deadline misses, period jitter percentiles, worst read-to-write latency, whether it ran
// under SCHED_FIFO), as a JSON object; NULL for a cycle that was not paced, as every cycle
// written before it.
constexpr const char* kMigration8 = R"sql(
ALTER TABLE cycles ADD COLUMN pace_json TEXT;
)sql";

// Version 9: why a calibration was interrupted (estimator/interruption.hpp: an abort, motion not
// permitted, the device taken over), for people, and at which device time. NULL for a cycle that
// completed; an interrupted cycle has no joint_results rows, so trends and drift never see it.
constexpr const char* kMigration9 = R"sql(
ALTER TABLE cycles ADD COLUMN interruption TEXT
  CHECK (interruption IS NULL OR
         interruption IN ('stop_requested', 'motion_not_permitted', 'taken_over'));
ALTER TABLE cycles ADD COLUMN interruption_reason TEXT;
ALTER TABLE cycles ADD COLUMN interrupted_at_s REAL;
)sql";

// Version 10: the versions of each device's calibration (daemon/calibration): the values of
// every accepted calibration as the device was given them (the JSON object of
// calibration_versions.hpp), numbered per device; and every hand-over of a version to the
// device, after its calibration or by a rollback, with what the driver did. The version in effect
// at a time is the latest hand-over before it that the driver did not refuse.
constexpr const char* kMigration10 = R"sql(
CREATE TABLE calibration_versions (
  device_ref INTEGER NOT NULL REFERENCES devices(id),
  version INTEGER NOT NULL CHECK (version >= 1),
  cycle_ref INTEGER REFERENCES cycles(id) ON DELETE SET NULL,
  cycle INTEGER NOT NULL,
  calibrated_unix_s REAL NOT NULL,
  model TEXT NOT NULL,
  values_json TEXT NOT NULL,
  PRIMARY KEY (device_ref, version)
) STRICT;
CREATE TABLE calibration_handovers (
  id INTEGER PRIMARY KEY,
  device_ref INTEGER NOT NULL,
  version INTEGER NOT NULL,
  handed_unix_s REAL NOT NULL,
  activation TEXT NOT NULL CHECK (activation IN ('calibration', 'rollback')),
  applied TEXT NOT NULL CHECK (applied IN ('applied', 'not_supported', 'failed')),
  reason TEXT NOT NULL DEFAULT '',
  FOREIGN KEY (device_ref, version) REFERENCES calibration_versions(device_ref, version)
) STRICT;
CREATE INDEX calibration_handovers_by_device ON calibration_handovers(device_ref, handed_unix_s);
)sql";

constexpr std::array<const char*, kSchemaVersion> kMigrations{
    kMigration1, kMigration2, kMigration3, kMigration4, kMigration5,
    kMigration6, kMigration7, kMigration8, kMigration9, kMigration10};

}  // namespace

void migrate(const Connection& connection, int target_version) {
  if (target_version < 1 || target_version > kSchemaVersion) {
    throw StoreError("history database " + connection.path().string() +
                         ": no migration to schema version " + std::to_string(target_version),
                     0);
  }
  for (int version = 1; version <= target_version; ++version) {
    // IMMEDIATE takes the write lock first, so two processes opening a fresh file cannot both
    // run the same migration; the version is re-read under the lock.
    Transaction transaction(connection);
    const auto current = connection.query_int("PRAGMA user_version", "reading schema version");
    if (current == version - 1) {
      if (version == 1) {
        connection.execute("PRAGMA application_id = " + std::to_string(kApplicationId),
                           "marking the file as a gravitas database");
      }
      connection.execute(kMigrations[static_cast<std::size_t>(version - 1)],
                         "migrating schema to version " + std::to_string(version));
      connection.execute("PRAGMA user_version = " + std::to_string(version),
                         "recording schema version");
    }
    transaction.commit();
  }
}

}  // namespace gravitas::daemon::store
