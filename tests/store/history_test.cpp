// The history store on real SQLite files: pragmas, round trips, filters, faults, verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "daemon/store/history_writer.hpp"
#include "daemon/store/schema.hpp"
#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

using estimator::JointStatus;

constexpr double kT0 = 1.7e9;  // 2023-11-14, a fixed origin for reproducible times

CycleRecord make_record(std::uint64_t seed, int joints, int trace, double started) {
  CycleRecord record;
  record.result = test::random_result(seed, joints, trace);
  record.started_unix_s = started;
  record.ended_unix_s = started + 60.0;
  record.settings = {{"method", record.result.method}, {"degree", 4}};
  return record;
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(History, WriterSetsTheDocumentedPragmas) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  const auto& c = store.connection();
  EXPECT_EQ(c.query_text("PRAGMA journal_mode", "t"), "wal");
  EXPECT_EQ(c.query_int("PRAGMA synchronous", "t"), 2);  // FULL
  EXPECT_EQ(c.query_int("PRAGMA foreign_keys", "t"), 1);
  EXPECT_EQ(c.query_int("PRAGMA user_version", "t"), kSchemaVersion);
  EXPECT_EQ(c.query_int("PRAGMA application_id", "t"), kApplicationId);
  EXPECT_EQ(c.query_int("PRAGMA busy_timeout", "t"), 10000);
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  EXPECT_FALSE(store.read_only());
}

TEST(History, CyclesRoundTripExactly) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  std::set<std::string> device_ids;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto record = make_record(seed, 1 + static_cast<int>(seed % 6), 30,
                              kT0 + 3600.0 * static_cast<double>(seed));
    record.device_id = "dev-" + std::to_string(seed % 3) + "-" + record.result.device;
    device_ids.insert(record.device_id);
    const auto id = store.insert_cycle(record);
    const auto back = store.cycle(id);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->device_id, record.device_id);
    EXPECT_EQ(back->started_unix_s, record.started_unix_s);
    EXPECT_EQ(back->ended_unix_s, record.ended_unix_s);
    EXPECT_EQ(back->settings, record.settings);
    EXPECT_EQ(back->result.device, record.result.device);
    EXPECT_EQ(back->result.seed, record.result.seed);
    EXPECT_EQ(back->result.method, record.result.method);
    EXPECT_EQ(back->result.status, record.result.status);
    EXPECT_EQ(back->result.sim_time_s, record.result.sim_time_s);
    ASSERT_EQ(back->result.joints.size(), record.result.joints.size());
    for (std::size_t j = 0; j < record.result.joints.size(); ++j) {
      const auto& a = back->result.joints[j];
      const auto& b = record.result.joints[j];
      EXPECT_EQ(a.joint, b.joint);
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.reason, b.reason);
      EXPECT_TRUE(same(a.gain_deg_per_v, b.gain_deg_per_v));
      EXPECT_TRUE(same(a.offset_ci95_deg[1], b.offset_ci95_deg[1]));
      EXPECT_TRUE(same(a.viscous_friction_n_m_s_per_rad, b.viscous_friction_n_m_s_per_rad));
      EXPECT_TRUE(same(a.true_offset_deg, b.true_offset_deg));
      EXPECT_TRUE(same(a.reversal_distortion, b.reversal_distortion));
      EXPECT_EQ(a.polynomial, b.polynomial);
    }
    ASSERT_EQ(back->result.trace.size(), record.result.trace.size());
    EXPECT_EQ(back->result.trace.back().parameters, record.result.trace.back().parameters);
    ASSERT_EQ(back->result.gravity_model.size(), record.result.gravity_model.size());
    for (std::size_t i = 0; i < record.result.gravity_model.size(); ++i) {
      EXPECT_EQ(back->result.gravity_model[i].joint, record.result.gravity_model[i].joint);
      EXPECT_EQ(back->result.gravity_model[i].direction, record.result.gravity_model[i].direction);
      EXPECT_EQ(back->result.gravity_model[i].first_moment_kg_m,
                record.result.gravity_model[i].first_moment_kg_m);
    }
  }
  EXPECT_EQ(store.cycle_count(), 40);
  EXPECT_EQ(store.devices().size(), device_ids.size());
  EXPECT_EQ(store.integrity_check(), "ok");
}

TEST(History, HugeSeedSurvives) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  auto record = make_record(3, 2, 0, kT0);
  record.result.seed = 0xFFFFFFFFFFFFFFF0ULL;
  EXPECT_EQ(store.cycle(store.insert_cycle(record))->result.seed, record.result.seed);
}

TEST(History, TracesAreDownsampledPerSeriesKeepingTheEnds) {
  test::TempDir dir;
  auto store =
      HistoryWriter::open_writer(dir.file("h.db"), StoreOptions{.max_trace_points_per_series = 50});
  auto record = make_record(5, 2, 0, kT0);
  for (int i = 0; i < 3000; ++i) {
    record.result.trace.push_back(
        {0.001 * i, i < 1000 ? 1 : 2, i < 1000 ? "gain" : "offset", {static_cast<double>(i)}});
  }
  const auto back = store.cycle(store.insert_cycle(record));
  ASSERT_EQ(back->result.trace.size(), 100U);
  EXPECT_EQ(back->result.trace.front().parameters[0], 0.0);
  EXPECT_EQ(back->result.trace[49].parameters[0], 999.0);
  EXPECT_EQ(back->result.trace[50].parameters[0], 1000.0);
  EXPECT_EQ(back->result.trace.back().parameters[0], 2999.0);
  for (std::size_t i = 1; i < back->result.trace.size(); ++i) {
    EXPECT_LT(back->result.trace[i - 1].time_s, back->result.trace[i].time_s);
  }
}

TEST(History, DamagedGravityModelIsAClearError) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  auto record = make_record(2, 2, 0, kT0);
  ASSERT_FALSE(record.result.gravity_model.empty());
  const auto id = store.insert_cycle(record);
  for (const char* damage : {"not json", R"([{"joint": 1}])", R"({"joint": 1})"}) {
    SCOPED_TRACE(damage);
    Statement edit(store.connection(), "UPDATE cycles SET gravity_model_json = ?1 WHERE id = ?2");
    edit.bind(1, std::string(damage)).bind(2, id);
    edit.run();
    try {
      (void)store.cycle(id);
      FAIL() << "read a damaged gravity model";
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find("gravity model of cycle"), std::string::npos)
          << error.what();
    }
  }
}

// Found by tests/fuzz/store_json_fuzz.cpp (corpus/store_json/hypotheses-*): a hypotheses column
// that is JSON but not an array of objects ended the reader with nlohmann's type_error.
TEST(History, DamagedVerdictHypothesesAreAClearError) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  store.register_device({"two-link", "two-link", kT0});
  const auto id = store.insert_verdict({.device_id = "two-link",
                                        .time_unix_s = kT0,
                                        .joint = 1,
                                        .severity = Severity::kWarn,
                                        .hypotheses = {{"sensor_gain", 0.7}}});
  for (const char* damage : {R"([1, "x"])", R"({"kind": "x"})", R"([{"kind": 7}])",
                             R"([{"kind": "x", "confidence": "high"}])"}) {
    SCOPED_TRACE(damage);
    Statement edit(store.connection(),
                   "UPDATE health_verdicts SET hypotheses_json = ?1 WHERE id = ?2");
    edit.bind(1, std::string(damage)).bind(2, id);
    edit.run();
    try {
      (void)store.verdicts({});
      FAIL() << "read damaged hypotheses";
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find("hypotheses"), std::string::npos) << error.what();
    }
  }
  Statement repair(store.connection(), "UPDATE health_verdicts SET hypotheses_json = ?1");
  repair.bind(1, std::string(R"([{"kind": "tendon_slack"}])")).run();
  const auto verdicts = store.verdicts({});
  ASSERT_EQ(verdicts.size(), 1U);
  ASSERT_EQ(verdicts[0].hypotheses.size(), 1U);
  EXPECT_EQ(verdicts[0].hypotheses[0].kind, "tendon_slack");
  EXPECT_EQ(verdicts[0].hypotheses[0].confidence, 0.0);
}

TEST(History, MalformedRecordsAreRefusedAndStoreNothing) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  auto record = make_record(1, 2, 3, kT0);
  record.result.joints[1].joint = 1;
  EXPECT_THROW((void)store.insert_cycle(record), std::invalid_argument);
  record = make_record(1, 2, 3, kT0);
  record.ended_unix_s = kT0 - 1.0;
  EXPECT_THROW((void)store.insert_cycle(record), std::invalid_argument);
  record = make_record(1, 2, 3, NAN);
  EXPECT_THROW((void)store.insert_cycle(record), std::invalid_argument);
  record = make_record(1, 2, 3, kT0);
  record.result.device.clear();
  EXPECT_THROW((void)store.insert_cycle(record), std::invalid_argument);
  EXPECT_EQ(store.cycle_count(), 0);
}

TEST(History, DeviceModelConflictRollsTheCycleBack) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  auto record = make_record(2, 2, 3, kT0);
  record.device_id = "serial-1";
  (void)store.insert_cycle(record);
  auto other = make_record(3, 6, 3, kT0 + 10);
  other.device_id = "serial-1";
  EXPECT_THROW((void)store.insert_cycle(other), StoreError);
  EXPECT_EQ(store.cycle_count(), 1);
}

TEST(History, GroupedWritesAreAllOrNothing) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  EXPECT_THROW(store.in_transaction([&] {
    (void)store.insert_cycle(make_record(1, 2, 3, kT0));
    (void)store.insert_cycle(make_record(2, 2, 3, kT0 + 1));
    throw std::runtime_error("daemon failed between the two cycles");
  }),
               std::runtime_error);
  EXPECT_EQ(store.cycle_count(), 0);
  store.in_transaction([&] {
    const auto id = store.insert_cycle(make_record(1, 2, 3, kT0));
    (void)store.insert_verdict(
        {.device_id = "two-link", .cycle = id, .time_unix_s = kT0, .joint = 1});
  });
  EXPECT_EQ(store.cycle_count(), 1);
  EXPECT_EQ(store.verdicts({}).size(), 1U);
}

class HistoryFilters : public ::testing::Test {
 protected:
  void SetUp() override {
    store_.emplace(HistoryWriter::open_writer(dir_.file("h.db")));
    for (int i = 0; i < 100; ++i) {
      auto record =
          make_record(static_cast<std::uint64_t>(i) + 1, i % 2 == 0 ? 2 : 6, 0, kT0 + 3600.0 * i);
      record.device_id = std::string(i % 2 == 0 ? "a" : "b");
      (void)store_->insert_cycle(record);
    }
  }
  test::TempDir dir_;
  std::optional<HistoryWriter> store_;
};

TEST_F(HistoryFilters, JointTimeDeviceStatusAndLimit) {
  const auto all = store_->history({});
  EXPECT_EQ(all.size(), 50U * 2 + 50U * 6);
  for (std::size_t i = 1; i < all.size(); ++i) {
    EXPECT_LE(all[i - 1].started_unix_s, all[i].started_unix_s);
  }
  const auto joint2 = store_->history({.joint = 2});
  EXPECT_EQ(joint2.size(), 100U);
  const auto since = store_->history(
      {.joint = 2, .since_unix_s = kT0 + 3600.0 * 90, .until_unix_s = kT0 + 3600.0 * 95});
  EXPECT_EQ(since.size(), 6U);
  EXPECT_EQ(since.front().started_unix_s, kT0 + 3600.0 * 90);
  const auto device_b = store_->history({.device_id = "b", .joint = 5});
  EXPECT_EQ(device_b.size(), 50U);
  const auto device_b_all = store_->history({.device_id = "b"});
  EXPECT_EQ(device_b_all.size(), 300U);
  for (const auto& row : device_b_all) {
    EXPECT_EQ(row.device_id, "b");
    EXPECT_EQ(row.model, "six-dof");
  }
  const auto last = store_->history({.joint = 1, .limit = 7});
  ASSERT_EQ(last.size(), 7U);
  EXPECT_EQ(last.back().started_unix_s, kT0 + 3600.0 * 99);
  EXPECT_EQ(last.front().started_unix_s, kT0 + 3600.0 * 93);
  for (const auto& row : store_->history({.status = JointStatus::kDiverged})) {
    EXPECT_EQ(row.result.status, JointStatus::kDiverged);
  }
  std::size_t not_converged = 0;
  for (const auto& row : all) {
    not_converged += row.result.status != JointStatus::kConverged ? 1 : 0;
  }
  EXPECT_GT(not_converged, 0U);
  EXPECT_TRUE(store_->history({.device_id = "nobody"}).empty());
}

TEST(History, FaultEventsOpenEscalateClear) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  const auto cycle = store.insert_cycle(make_record(1, 2, 0, kT0));
  FaultEvent event{.device_id = "two-link",
                   .joint = 2,
                   .kind = "sensor_gain",
                   .severity = Severity::kWarn,
                   .confidence = 0.7,
                   .evidence = {{"cusum", 5.4}},
                   .opened_unix_s = kT0,
                   .opened_cycle = cycle};
  const auto id = store.open_fault(event);
  (void)store.open_fault({.device_id = "two-link",
                          .joint = 1,
                          .kind = "tendon_slack",
                          .confidence = 0.4,
                          .opened_unix_s = kT0 + 5});
  store.escalate_fault(id, Severity::kError, kT0 + 100, 0.95, {{"cusum", 12.0}});
  auto open = store.faults({.open_only = true});
  ASSERT_EQ(open.size(), 2U);
  EXPECT_EQ(open[0].severity, Severity::kError);
  EXPECT_EQ(open[0].evidence["cusum"], 12.0);
  EXPECT_EQ(*open[0].escalated_unix_s, kT0 + 100);
  EXPECT_EQ(*open[0].opened_cycle, cycle);
  store.clear_fault(id, kT0 + 200, cycle);
  EXPECT_THROW(store.clear_fault(id, kT0 + 300), StoreError);
  EXPECT_THROW(store.escalate_fault(id, Severity::kWarn, kT0, 0.5, {}), StoreError);
  open = store.faults({.open_only = true});
  ASSERT_EQ(open.size(), 1U);
  EXPECT_EQ(open[0].kind, "tendon_slack");
  const auto all = store.faults({.joint = 2});
  ASSERT_EQ(all.size(), 1U);
  EXPECT_FALSE(all[0].is_open());
  EXPECT_EQ(*all[0].cleared_unix_s, kT0 + 200);
  EXPECT_THROW((void)store.open_fault({.device_id = "ghost", .kind = "x", .opened_unix_s = kT0}),
               std::invalid_argument);
  event.confidence = 1.5;
  EXPECT_THROW((void)store.open_fault(event), std::invalid_argument);
}

TEST(History, VerdictsKeepHypothesesEvidenceAndTrend) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  const auto cycle = store.insert_cycle(make_record(1, 2, 0, kT0));
  for (int i = 0; i < 5; ++i) {
    (void)store.insert_verdict({.device_id = "two-link",
                                .cycle = cycle,
                                .time_unix_s = kT0 + i,
                                .joint = i % 3,
                                .severity = i == 4 ? Severity::kStale : Severity::kWarn,
                                .hypotheses = {{"sensor_gain", 0.8}, {"motor_torque", 0.1}},
                                .evidence = {{"z", i}},
                                .trend = {{"cycles_to_limit", 10 - i}},
                                .message = "m" + std::to_string(i)});
  }
  const auto all = store.verdicts({});
  ASSERT_EQ(all.size(), 5U);
  EXPECT_EQ(all[4].severity, Severity::kStale);
  ASSERT_EQ(all[2].hypotheses.size(), 2U);
  EXPECT_EQ(all[2].hypotheses[0].kind, "sensor_gain");
  EXPECT_EQ(all[2].trend["cycles_to_limit"], 8);
  EXPECT_EQ(store.verdicts({.joint = 0}).size(), 2U);
  const auto newest = store.verdicts({.limit = 2});
  ASSERT_EQ(newest.size(), 2U);
  EXPECT_EQ(newest[1].message, "m4");
}

TEST(History, RunsAreRecorded) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  const auto run = store.begin_run(
      {.started_unix_s = kT0, .software_version = "0.1.0", .hostname = "h", .pid = 42});
  auto record = make_record(1, 2, 0, kT0 + 1);
  record.run = run;
  const auto id = store.insert_cycle(record);
  store.end_run(run, kT0 + 100);
  EXPECT_EQ(*store.cycle(id)->run, run);
  EXPECT_THROW(store.end_run(run + 100, kT0), StoreError);
  record.run = run + 100;  // no such run: the foreign key refuses it
  EXPECT_THROW((void)store.insert_cycle(record), StoreError);
}

}  // namespace
}  // namespace gravitas::daemon::store

namespace gravitas::daemon::store {
namespace {

TEST(History, AnInterruptedCalibrationKeepsWhyAndNoEstimates) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  for (const auto why :
       {estimator::Interruption::kStopRequested, estimator::Interruption::kMotionNotPermitted,
        estimator::Interruption::kTakenOver}) {
    auto record = make_record(7, 2, 10, kT0);
    record.device_id = "hand-" + std::string(estimator::to_string(why));
    record.result.interrupted = true;
    record.result.status = "interrupted";
    record.result.interruption = why;
    record.result.interruption_reason = "because " + std::string(estimator::to_string(why));
    record.result.interrupted_at_s = 3.25;
    const auto back = store.cycle(store.insert_cycle(record));
    ASSERT_TRUE(back);
    EXPECT_TRUE(back->result.interrupted);
    EXPECT_EQ(back->result.interruption, why);
    EXPECT_EQ(back->result.interruption_reason, record.result.interruption_reason);
    EXPECT_EQ(back->result.interrupted_at_s, 3.25);
    EXPECT_EQ(back->result.status, "interrupted");
    EXPECT_TRUE(back->result.joints.empty()) << "trends and drift must never see it";
  }
  const auto completed = store.cycle(store.insert_cycle(make_record(8, 2, 0, kT0 + 60.0)));
  ASSERT_TRUE(completed);
  EXPECT_FALSE(completed->result.interrupted);
  EXPECT_EQ(completed->result.joints.size(), 2U);
  // The column takes only the three spellings: a damaged one is a clear error.
  Statement edit(store.connection(), "UPDATE cycles SET interruption = 'bored' WHERE id = 1");
  EXPECT_THROW(edit.run(), StoreError);
}

}  // namespace
}  // namespace gravitas::daemon::store
