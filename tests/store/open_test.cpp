// Opening real files: creation and migrations, and refusing what is not ours to touch.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <iterator>
#include <random>

#include "daemon/store/database_path.hpp"
#include "daemon/store/history_writer.hpp"
#include "daemon/store/joint_columns.hpp"
#include "daemon/store/schema.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

std::string contents(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::string error_of(const std::function<void()>& open) {
  try {
    open();
  } catch (const StoreError& error) {
    return error.what();
  }
  return "(no error)";
}

std::vector<std::string> table_names(const Connection& connection) {
  Statement select(connection, "SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name");
  std::vector<std::string> names;
  while (select.step()) {
    names.push_back(select.column_text(0));
  }
  return names;
}

TEST(StoreOpen, CreatesAndMigratesAMissingFile) {
  test::TempDir dir;
  const auto path = dir.file("new.db");
  {
    auto store = HistoryWriter::open_writer(path);
    EXPECT_EQ(store.schema_version(), kSchemaVersion);
    EXPECT_EQ(store.connection().query_int(
                  "SELECT count(*) FROM sqlite_schema WHERE name = 'joint_results_trend'", "t"),
              1);
    EXPECT_EQ(table_names(store.connection()),
              (std::vector<std::string>{"calibration_handovers", "calibration_versions", "cycles",
                                        "daemon_runs", "devices", "fault_events", "health_verdicts",
                                        "joint_results", "rebaseline_marks", "trace_points"}));
  }
  auto again = HistoryWriter::open_writer(path);
  EXPECT_EQ(again.schema_version(), kSchemaVersion);
  EXPECT_EQ(again.integrity_check(), "ok");
}

TEST(StoreOpen, MigratesAnEmptyFile) {
  test::TempDir dir;
  const auto path = dir.file("empty.db");
  std::ofstream(path).close();
  ASSERT_EQ(std::filesystem::file_size(path), 0U);
  auto store = HistoryWriter::open_writer(path);
  EXPECT_EQ(store.connection().query_int("PRAGMA user_version", "t"), kSchemaVersion);
  EXPECT_EQ(store.connection().query_int("PRAGMA application_id", "t"), kApplicationId);
}

// A database as an older binary (schema `version`) left it, with data written through the
// version-1 tables only.
void make_old_version(const std::filesystem::path& path, int version) {
  Connection connection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  connection.execute("PRAGMA journal_mode = WAL", "t");
  migrate(connection, version);
  connection.execute(R"sql(
    INSERT INTO devices(id, device_id, model, first_seen_unix_s) VALUES (1, 'old', 'two-link', 1e9);
    INSERT INTO cycles(id, device_ref, started_unix_s, ended_unix_s, seed, method, status,
                       sim_time_s, wall_time_s, joint_count, trace_point_count)
      VALUES (1, 1, 1e9, 1e9 + 60, 7, 'paper', 'ok', 61.5, 0.04, 1, 1);
    INSERT INTO joint_results(device_ref, joint, started_unix_s, cycle_ref, status, reason,
                              gain_deg_per_v, offset_deg, polynomial_json)
      VALUES (1, 1, 1e9, 1, 'converged', '', -7.6, -17.5, '[0.1,0.2]');
    INSERT INTO trace_points(cycle_ref, seq, time_s, joint, phase, parameters_json)
      VALUES (1, 0, 0.5, 1, 'gain', '[1.0,2.0]');
  )sql",
                     "t");
}

std::string drift_query_plan(const Connection& connection) {
  Statement plan(connection,
                 "EXPLAIN QUERY PLAN SELECT started_unix_s, cycle_ref, gain_deg_per_v, "
                 "torque_residual_rms_n_m FROM joint_results WHERE device_ref = 1 AND joint = 1 "
                 "AND started_unix_s >= 0 AND started_unix_s <= 1e300 AND status = 'converged' "
                 "ORDER BY started_unix_s");
  std::string text;
  while (plan.step()) {
    text += plan.column_text(3) + "\n";
  }
  return text;
}

class StoreMigration : public ::testing::TestWithParam<int> {};

// kJointColumns (what is bound and read) against joint_results as each version's migrations
// create it: the same columns in the same order, each one present from its since_version on.
TEST(StoreSchema, JointColumnTableMatchesTheSchemaOfEveryVersion) {
  for (int version = 1; version <= kSchemaVersion; ++version) {
    test::TempDir dir;
    Connection connection(dir.file("h.db"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    migrate(connection, version);
    Statement info(connection, "SELECT name FROM pragma_table_info('joint_results') ORDER BY cid");
    std::vector<std::string> actual;
    while (info.step()) {
      actual.push_back(info.column_text(0));
    }
    std::vector<std::string> expected(kJointKeyColumns.begin(), kJointKeyColumns.end());
    for (const auto& column : kJointColumns) {
      if (column.since_version <= version) {
        expected.emplace_back(column.name);
      }
    }
    EXPECT_EQ(actual, expected) << "schema version " << version;
  }
}

TEST_P(StoreMigration, FromAnOlderVersionKeepsItsData) {
  const int old_version = GetParam();
  test::TempDir dir;
  const auto path = dir.file("old.db");
  make_old_version(path, old_version);
  {
    auto reader = HistoryReader::open_reader(path);
    EXPECT_EQ(reader.schema_version(), old_version);
    EXPECT_EQ(reader.history({}).size(), 1U);
    EXPECT_EQ(reader.drift({}).size(), std::size(kAllDriftParameters));
    EXPECT_TRUE(reader.faults({}).empty());
    EXPECT_EQ(reader.cycle(1)->kind, CycleKind::kCalibration);
  }
  auto store = HistoryWriter::open_writer(path);
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  EXPECT_EQ(store.connection().query_int("PRAGMA user_version", "t"), kSchemaVersion);
  const auto rows = store.history({});
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].device_id, "old");
  EXPECT_EQ(rows[0].result.gain_deg_per_v, -7.6);
  EXPECT_EQ(rows[0].result.polynomial, (std::vector<double>{0.1, 0.2}));
  EXPECT_TRUE(std::isnan(rows[0].result.inertia_kg_m2));
  // Written before version 4: the backlash probe did not run.
  EXPECT_TRUE(std::isnan(rows[0].result.reversal_distortion));
  const auto cycle = store.cycle(1);
  ASSERT_TRUE(cycle.has_value());
  EXPECT_EQ(cycle->result.trace.size(), 1U);
  // Written before version 5: no gravity model was stored.
  EXPECT_TRUE(cycle->result.gravity_model.empty());
  EXPECT_EQ(cycle->result.seed, 7U);
  // Written before version 7: every cycle was a full calibration.
  EXPECT_EQ(cycle->kind, CycleKind::kCalibration);
  EXPECT_TRUE(cycle->check_joints.is_null());
  // Written before version 8: no cycle was paced.
  EXPECT_TRUE(cycle->pace.is_null());
  // A quick check after the migration: stored with its kind and outcome, outside the trends.
  CycleRecord check_cycle;
  check_cycle.device_id = "old";
  check_cycle.started_unix_s = 1e9 + 200;
  check_cycle.ended_unix_s = 1e9 + 210;
  check_cycle.result.device = "two-link";
  check_cycle.result.status = "failed";
  check_cycle.check.emplace();
  check_cycle.check->status = "failed";
  estimator::JointCheck failed_joint;
  failed_joint.joint = 1;
  failed_joint.checked = true;
  failed_joint.passed = false;
  failed_joint.cause = estimator::CheckCause::kOffsetChanged;
  check_cycle.check->joints.push_back(failed_joint);
  const CycleId check_id = store.insert_cycle(check_cycle);
  const auto stored_check = store.cycle(check_id);
  ASSERT_TRUE(stored_check.has_value());
  EXPECT_EQ(stored_check->kind, CycleKind::kCheck);
  ASSERT_EQ(stored_check->check_joints.size(), 1U) << stored_check->check_joints.dump();
  EXPECT_EQ(stored_check->check_joints[0].at("cause"), "offset_changed");
  EXPECT_TRUE(stored_check->pace.is_null());
  // A paced cycle after the migration: its figures are stored and read back verbatim.
  CycleRecord paced_cycle = check_cycle;
  paced_cycle.started_unix_s = 1e9 + 300;
  paced_cycle.ended_unix_s = 1e9 + 310;
  paced_cycle.pace = {{"misses", 3}, {"periods", 10000}, {"jitter_p99_s", 8.5e-5}};
  const auto stored_paced = store.cycle(store.insert_cycle(paced_cycle));
  ASSERT_TRUE(stored_paced.has_value());
  EXPECT_EQ(stored_paced->pace, paced_cycle.pace);
  EXPECT_EQ(store.history({}).size(), 1U);
  const auto fault = store.open_fault(
      {.device_id = "old", .joint = 1, .kind = "sensor_gain", .opened_unix_s = 1e9 + 100});
  EXPECT_EQ(store.faults({.open_only = true}).at(0).id, fault);
  (void)test::fill_history(store, {.device_id = "old", .cycles = 30, .first_start_unix_s = 1.1e9});
  const auto trend = store.drift({.joint = 1, .parameters = {DriftParameter::kGain}});
  ASSERT_EQ(trend.size(), 1U);
  EXPECT_GT(trend[0].count, 20);
  EXPECT_EQ(store.integrity_check(), "ok");
  EXPECT_EQ(store.connection().query_int("SELECT count(*) FROM pragma_foreign_key_check", "t"), 0);
  // Version 3's index serves the trend scan (the benchmark's drift figure depends on it).
  EXPECT_NE(drift_query_plan(store.connection()).find("COVERING INDEX joint_results_trend"),
            std::string::npos)
      << drift_query_plan(store.connection());
}

INSTANTIATE_TEST_SUITE_P(EveryOlderVersion, StoreMigration, ::testing::Range(1, kSchemaVersion));

TEST(StoreOpen, RefusesANewerDatabaseWithoutTouchingIt) {
  test::TempDir dir;
  const auto path = dir.file("newer.db");
  {
    (void)HistoryWriter::open_writer(path);
    Connection raw(path, SQLITE_OPEN_READWRITE);
    raw.execute("PRAGMA user_version = 99", "t");
  }
  const auto before = contents(path);
  const auto writer = error_of([&] { (void)HistoryWriter::open_writer(path); });
  EXPECT_NE(writer.find("schema version 99, newer"), std::string::npos) << writer;
  EXPECT_NE(writer.find("upgrade gravitas"), std::string::npos) << writer;
  const auto reader = error_of([&] { (void)HistoryReader::open_reader(path); });
  EXPECT_NE(reader.find("newer"), std::string::npos) << reader;
  EXPECT_EQ(contents(path), before);
}

TEST(StoreOpen, RefusesAForeignSqliteDatabaseWithoutTouchingIt) {
  test::TempDir dir;
  const auto path = dir.file("foreign.db");
  {
    Connection raw(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    raw.execute("CREATE TABLE customers(id INTEGER PRIMARY KEY, name TEXT)", "t");
  }
  const auto before = contents(path);
  const auto writer = error_of([&] { (void)HistoryWriter::open_writer(path); });
  EXPECT_NE(writer.find("not a gravitas history"), std::string::npos) << writer;
  const auto reader = error_of([&] { (void)HistoryReader::open_reader(path); });
  EXPECT_NE(reader.find("not a gravitas history"), std::string::npos) << reader;
  EXPECT_EQ(contents(path), before);

  const auto other = dir.file("other-app.db");
  {
    Connection raw(other, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    raw.execute("PRAGMA application_id = 1234", "t");
  }
  EXPECT_NE(error_of([&] { (void)HistoryWriter::open_writer(other); }).find("application_id"),
            std::string::npos);
}

TEST(StoreOpen, RefusesAFileThatIsNotADatabase) {
  test::TempDir dir;
  const auto path = dir.file("garbage.db");
  {
    std::ofstream file(path, std::ios::binary);
    std::mt19937 rng(3);
    for (int i = 0; i < 8192; ++i) {
      file.put(static_cast<char>(rng() & 0xff));
    }
  }
  const auto before = contents(path);
  const auto writer = error_of([&] { (void)HistoryWriter::open_writer(path); });
  EXPECT_NE(writer.find("not a SQLite database"), std::string::npos) << writer;
  const auto reader = error_of([&] { (void)HistoryReader::open_reader(path); });
  EXPECT_NE(reader.find("not a SQLite database"), std::string::npos) << reader;
  EXPECT_EQ(contents(path), before);
}

TEST(StoreOpen, ReportsCorruptionClearly) {
  test::TempDir dir;
  const auto path = dir.file("corrupt.db");
  {
    auto store = HistoryWriter::open_writer(path);
    (void)test::fill_history(store, {.cycles = 400, .joints = 6, .trace_points = 50});
  }
  // Closed cleanly: everything is in the main file (the kept WAL is empty).
  ASSERT_EQ(std::filesystem::file_size(dir.file("corrupt.db-wal")), 0U);
  {
    // Overwrite pages in the middle of the file, keeping the header and schema page intact.
    std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
    const auto size = static_cast<std::streamoff>(std::filesystem::file_size(path));
    std::mt19937 rng(11);
    for (std::streamoff offset = 4 * 4096; offset < size - 4096; offset += 4096 * 3) {
      file.seekp(offset);
      for (int i = 0; i < 4096; ++i) {
        file.put(static_cast<char>(rng() & 0xff));
      }
    }
  }
  const auto message = error_of([&] {
    auto store = HistoryReader::open_reader(path);
    (void)store.history({});
    (void)store.drift({});
    for (store::CycleId id = 1; id <= 400; ++id) {
      (void)store.cycle(id);
    }
  });
  EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
  auto store = HistoryReader::open_reader(path);
  EXPECT_NE(store.integrity_check(), "ok");
}

TEST(StoreOpen, ReaderRefusesMissingAndEmptyFilesAndCreatesNothing) {
  test::TempDir dir;
  const auto missing = dir.file("missing.db");
  const auto message = error_of([&] { (void)HistoryReader::open_reader(missing); });
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_NE(message.find("--db"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(missing));
  const auto empty = dir.file("empty.db");
  std::ofstream(empty).close();
  EXPECT_NE(error_of([&] { (void)HistoryReader::open_reader(empty); }).find("is empty"),
            std::string::npos);
  EXPECT_EQ(std::filesystem::file_size(empty), 0U);
  EXPECT_NE(error_of([&] { (void)HistoryReader::open_reader(dir.path()); }).find("directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              (void)HistoryWriter::open_writer(dir.file("no/such/dir/h.db"));
            }).find("does not exist"),
            std::string::npos);
}

// A reader has no writing calls at all: the type, not a run-time check, keeps it read-only.
template <class Store>
concept CanInsertCycles = requires(Store store) { store.insert_cycle(CycleRecord{}); };
static_assert(!CanInsertCycles<HistoryReader>);
static_assert(CanInsertCycles<HistoryWriter>);

TEST(StoreOpen, ReaderNeverChangesTheFile) {
  test::TempDir dir;
  const auto path = dir.file("h.db");
  {
    auto store = HistoryWriter::open_writer(path);
    (void)test::fill_history(
        store,
        {.cycles = 50, .trace_points = 30, .drift = test::GainDrift{2, 20, 0.01}, .faults = true});
  }
  const auto before = contents(path);
  {
    auto reader = HistoryReader::open_reader(path);
    EXPECT_TRUE(reader.read_only());
    EXPECT_EQ(reader.history({}).size(), 100U);
    (void)reader.drift({});
    (void)reader.faults({});
    (void)reader.cycle(3);
    EXPECT_THROW(reader.connection().execute("DELETE FROM cycles", "t"), StoreError);
    EXPECT_THROW(reader.connection().execute("PRAGMA user_version = 5", "t"), StoreError);
  }
  EXPECT_EQ(contents(path), before);
}

TEST(StoreOpen, ReadersSeeCommittedDataWhileTheWriterHoldsItsLock) {
  test::TempDir dir;
  const auto path = dir.file("h.db");
  auto writer = HistoryWriter::open_writer(path);
  (void)test::fill_history(writer, {.cycles = 3});
  auto reader = HistoryReader::open_reader(path, {.busy_timeout = std::chrono::milliseconds(0)});
  writer.in_transaction([&] {
    (void)test::fill_history(writer, {.cycles = 5, .first_start_unix_s = 1.8e9});
    // Even with no busy timeout at all, WAL lets the reader through, at the last commit.
    EXPECT_EQ(reader.cycle_count(), 3);
    EXPECT_EQ(reader.history({.joint = 1}).size(), 3U);
  });
  EXPECT_EQ(reader.cycle_count(), 8);
}

TEST(StoreDatabasePath, ExplicitThenEnvironmentThenStateDirectoryThenDefault) {
  unsetenv("GRAVITAS_DB");
  unsetenv("STATE_DIRECTORY");
  EXPECT_EQ(resolve_database_path(std::nullopt), "/var/lib/gravitas/history.db");
  setenv("STATE_DIRECTORY", "/run/state/gravitas:/other", 1);
  EXPECT_EQ(resolve_database_path(std::nullopt), "/run/state/gravitas/history.db");
  setenv("GRAVITAS_DB", "/tmp/env.db", 1);
  EXPECT_EQ(resolve_database_path(std::nullopt), "/tmp/env.db");
  EXPECT_EQ(resolve_database_path(std::string("/tmp/flag.db")), "/tmp/flag.db");
  EXPECT_EQ(resolve_database_path(std::string()), "/tmp/env.db");
  unsetenv("GRAVITAS_DB");
  unsetenv("STATE_DIRECTORY");
}

}  // namespace
}  // namespace gravitas::daemon::store
