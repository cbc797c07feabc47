// The real `gravitas` binary on real database files: output formats parse, times and filters
// work, pictures are valid files, bad databases give a clear error and a non-zero exit, and the
// file is never changed by reading it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "daemon/store/history_writer.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/process.hpp"
#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::test {
namespace {

using nlohmann::json;
namespace store = daemon::store;

const std::string kGravitas = GRAVITAS_CLI_PATH;

std::string contents(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    out.push_back(line);
  }
  return out;
}

/// RFC 4180 records: fields may be quoted and then hold commas, quotes ("") and line breaks.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quoted field";
  return rows;
}

class HistoryCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = dir_->file("history.db");
    now_ = static_cast<double>(std::time(nullptr));
    auto history = store::HistoryWriter::open_writer(db_);
    // 300 hourly cycles ending now; joint 2's gain drifts from cycle 200 on.
    (void)fill_history(history, {.cycles = 300,
                                 .first_start_unix_s = now_ - 3600.0 * 299,
                                 .seed = 9,
                                 .trace_points = 90,
                                 .drift = GainDrift{2, 200, 0.001},
                                 .faults = true});
    store::CycleRecord awkward;
    awkward.result = random_result(77, 2, 30);
    awkward.result.joints[0].status = estimator::JointStatus::kSaturated;
    awkward.result.joints[0].reason = "motor A, \"clipped\"\nat 2.0 A";
    awkward.started_unix_s = now_ - 30 * 86400.0;
    awkward.ended_unix_s = awkward.started_unix_s + 60;
    awkward_cycle_ = history.insert_cycle(awkward);
    (void)history.insert_verdict({.device_id = "two-link",
                                  .cycle = awkward_cycle_,
                                  .time_unix_s = awkward.ended_unix_s,
                                  .joint = 1,
                                  .severity = store::Severity::kError,
                                  .hypotheses = {{"motor_torque", 0.6}},
                                  .message = "saturated"});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static ProcessResult gravitas(std::vector<std::string> arguments) {
    return run_process(kGravitas, arguments, {{"TZ", "UTC"}});
  }
  static std::vector<std::string> with_db(std::vector<std::string> arguments) {
    arguments.push_back("--db");
    arguments.push_back(db_.string());
    return arguments;
  }

  static TempDir* dir_;
  static std::filesystem::path db_;
  static double now_;
  static store::CycleId awkward_cycle_;
};

TempDir* HistoryCli::dir_ = nullptr;
std::filesystem::path HistoryCli::db_;
double HistoryCli::now_ = 0.0;
store::CycleId HistoryCli::awkward_cycle_ = 0;

TEST_F(HistoryCli, HistoryJsonIsOneValidArrayWithTheContractKeys) {
  const auto run =
      gravitas(with_db({"history", "--joint", "2", "--since", "1 day ago", "--format", "json"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json rows = json::parse(run.out);
  ASSERT_TRUE(rows.is_array());
  EXPECT_GE(rows.size(), 24U);
  EXPECT_LE(rows.size(), 25U);
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("joint"), 2);
    for (const char* key :
         {"cycle", "device_id", "device", "started_at", "started_unix_s", "status",
          "gain_deg_per_v", "offset_deg", "gain_ci95_deg_per_v", "offset_ci95_deg",
          "converged_after_s", "gravity_moment_n_m", "inertia_kg_m2", "coulomb_friction_n_m",
          "viscous_friction_n_m_s_per_rad", "torque_residual_rms_n_m", "true_gain_deg_per_v",
          "true_offset_deg"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
    EXPECT_GE(row.at("started_unix_s").get<double>(), now_ - 86400.0);
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_LE(rows[i - 1]["started_unix_s"], rows[i]["started_unix_s"]);
  }
}

TEST_F(HistoryCli, HistoryJsonlIsOneObjectPerLine) {
  const auto run = gravitas(with_db({"history", "--format", "jsonl", "--limit", "50"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto all = lines(run.out);
  ASSERT_EQ(all.size(), 50U);
  for (const auto& line : all) {
    const json object = json::parse(line);
    EXPECT_TRUE(object.is_object());
  }
  const auto empty = gravitas(with_db({"history", "--format", "jsonl", "--since", "tomorrow"}));
  EXPECT_EQ(empty.exit_code, 0);
  EXPECT_TRUE(empty.out.empty());
  const auto empty_json = gravitas(with_db({"history", "--format", "json", "--since", "tomorrow"}));
  EXPECT_EQ(json::parse(empty_json.out), json::array());
}

TEST_F(HistoryCli, HistoryCsvHasAHeaderAndQuotesAwkwardText) {
  const auto run = gravitas(with_db({"history", "--format", "csv", "--status", "saturated"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto rows = parse_csv(run.out);
  ASSERT_GE(rows.size(), 2U);
  const auto& header = rows.front();
  EXPECT_EQ(header.front(), "cycle");
  EXPECT_EQ(header.back(), "reason");
  bool found = false;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size()) << "row " << i;
    EXPECT_EQ(rows[i][8], "saturated");
    found = found || rows[i].back() == "motor A, \"clipped\"\nat 2.0 A";
  }
  EXPECT_TRUE(found);
}

TEST_F(HistoryCli, HistoryTableAndFilters) {
  const auto run = gravitas(with_db({"history", "--joint", "1", "--limit", "3"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto all = lines(run.out);
  ASSERT_EQ(all.size(), 4U);
  EXPECT_NE(all[0].find("gain[deg/V]"), std::string::npos);
  const auto until =
      gravitas(with_db({"history", "--format", "json", "--until", "2000-01-01T00:00:00Z"}));
  EXPECT_EQ(json::parse(until.out).size(), 0U);
  const auto device =
      gravitas(with_db({"history", "--device", "two-link", "--format", "json", "--since", "-3h"}));
  EXPECT_EQ(json::parse(device.out).size(), 6U);
}

TEST_F(HistoryCli, ShowPrintsOneCycleInFull) {
  const auto run =
      gravitas(with_db({"show", std::to_string(awkward_cycle_), "--format", "json", "--trace"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json cycle = json::parse(run.out);
  EXPECT_EQ(cycle.at("cycle"), awkward_cycle_);
  EXPECT_EQ(cycle.at("device"), "two-link");
  EXPECT_EQ(cycle.at("seed"), 77);
  EXPECT_EQ(cycle.at("joints").size(), 2U);
  EXPECT_EQ(cycle.at("joints")[0]["status"], "saturated");
  EXPECT_EQ(cycle.at("trace").size(), 30U);
  ASSERT_EQ(cycle.at("verdicts").size(), 1U);
  EXPECT_EQ(cycle.at("verdicts")[0]["severity"], "ERROR");
  const auto table = gravitas(with_db({"show", std::to_string(awkward_cycle_)}));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("saturated"), std::string::npos);
  EXPECT_NE(table.out.find("motor_torque"), std::string::npos);
  const auto missing = gravitas(with_db({"show", "999999"}));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("no cycle 999999"), std::string::npos) << missing.err;
}

// A quick check is a cycle of kind "check": show gives its per-joint outcome; history, which
// lists joint results, gives the calibrations only, each with its kind.
TEST(CheckCycleCli, ShowGivesTheKindAndTheOutcomeHistoryTheCalibrations) {
  TempDir dir;
  const auto path = dir.file("history.db");
  store::CycleId check_id = 0;
  {
    auto history = store::HistoryWriter::open_writer(path);
    (void)fill_history(history, {.cycles = 1});
    store::CycleRecord check;
    check.device_id = "two-link";
    check.started_unix_s = 2e9;
    check.ended_unix_s = 2e9 + 10;
    check.result.device = "two-link";
    check.result.status = "failed";
    check.check.emplace();
    check.check->status = "failed";
    estimator::JointCheck joint;
    joint.joint = 1;
    joint.checked = true;
    joint.passed = false;
    joint.cause = estimator::CheckCause::kGainChanged;
    joint.reason = "gain moved";
    check.check->joints.push_back(joint);
    check_id = history.insert_cycle(check);
  }
  const auto run = run_process(
      kGravitas, {"show", std::to_string(check_id), "--db", path.string(), "--format", "json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json cycle = json::parse(run.out);
  EXPECT_EQ(cycle.at("kind"), "check");
  EXPECT_EQ(cycle.at("status"), "failed");
  ASSERT_EQ(cycle.at("check").size(), 1U) << cycle.dump();
  EXPECT_EQ(cycle.at("check")[0].at("cause"), "gain_changed");
  const auto table =
      run_process(kGravitas, {"show", std::to_string(check_id), "--db", path.string()});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("kind check"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("gain moved"), std::string::npos) << table.out;
  const auto calibration =
      run_process(kGravitas, {"show", "1", "--db", path.string(), "--format", "json"});
  ASSERT_EQ(calibration.exit_code, 0) << calibration.err;
  EXPECT_EQ(json::parse(calibration.out).at("kind"), "calibration");
  const auto history =
      run_process(kGravitas, {"history", "--db", path.string(), "--format", "json"});
  ASSERT_EQ(history.exit_code, 0) << history.err;
  const json rows = json::parse(history.out);
  ASSERT_FALSE(rows.empty());
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("kind"), "calibration");
    EXPECT_NE(row.at("cycle"), check_id);
  }
}

TEST_F(HistoryCli, DriftFindsTheDriftingJoint) {
  const auto run =
      gravitas(with_db({"drift", "--joint", "2", "--param", "gain,offset", "--format", "json"}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json trends = json::parse(run.out);
  ASSERT_EQ(trends.size(), 2U);
  EXPECT_EQ(trends[0]["parameter"], "gain");
  EXPECT_TRUE(trends[0]["beyond_noise"].get<bool>());
  EXPECT_TRUE(trends[0]["drifting"].get<bool>());
  EXPECT_GT(trends[0]["slope_per_day"].get<double>(), 0.0);
  EXPECT_TRUE(trends[0]["drift_onset_at"].is_string());
  EXPECT_FALSE(trends[1]["drifting"].get<bool>());
  const auto jsonl = gravitas(with_db({"drift", "--format", "jsonl"}));
  ASSERT_EQ(jsonl.exit_code, 0) << jsonl.err;
  EXPECT_EQ(lines(jsonl.out).size(), 2U * 7U);
  for (const auto& line : lines(jsonl.out)) {
    EXPECT_TRUE(json::parse(line).is_object());
  }
  const auto csv = gravitas(with_db({"drift", "--format", "csv"}));
  const auto rows = parse_csv(csv.out);
  ASSERT_EQ(rows.size(), 1U + 14U);
  for (const auto& row : rows) {
    EXPECT_EQ(row.size(), rows.front().size());
  }
  const auto table = gravitas(with_db({"drift", "--joint", "2"}));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("YES"), std::string::npos);
}

TEST_F(HistoryCli, FaultsOpenAndAll) {
  const auto open = gravitas(with_db({"faults", "--open", "--format", "json"}));
  ASSERT_EQ(open.exit_code, 0) << open.err;
  const json events = json::parse(open.out);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0]["kind"], "sensor_gain");
  EXPECT_EQ(events[0]["severity"], "ERROR");
  EXPECT_TRUE(events[0]["open"].get<bool>());
  EXPECT_TRUE(events[0]["escalated_at"].is_string());
  const auto all = gravitas(with_db({"faults", "--format", "jsonl"}));
  EXPECT_EQ(lines(all.out).size(), 2U);
  const auto table = gravitas(with_db({"faults"}));
  EXPECT_NE(table.out.find("sensor_noise"), std::string::npos);
  const auto csv = parse_csv(gravitas(with_db({"faults", "--format", "csv"})).out);
  ASSERT_EQ(csv.size(), 3U);
  EXPECT_EQ(csv[1].size(), csv[0].size());
}

void expect_svg(const std::filesystem::path& path) {
  tinyxml2::XMLDocument document;
  ASSERT_EQ(document.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS)
      << path << ": " << document.ErrorStr();
  ASSERT_NE(document.RootElement(), nullptr);
  EXPECT_STREQ(document.RootElement()->Name(), "svg");
}

void expect_png(const std::filesystem::path& path) {
  const auto bytes = contents(path);
  ASSERT_GT(bytes.size(), 33U);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(8, 8), std::string("\0\0\0\x0dIHDR", 8));
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  EXPECT_EQ(be32(16), 1000U);
  EXPECT_EQ(be32(20), 560U);
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
}

TEST_F(HistoryCli, PlotsAreValidSvgAndPng) {
  const auto svg = dir_->file("drift.svg");
  auto run = gravitas(with_db({"plot", "drift", "--joint", "2", "--out", svg.string()}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_svg(svg);
  // The axes say what and in which unit; 300 hourly cycles span dates.
  EXPECT_NE(contents(svg).find("sensor gain [deg/V]"), std::string::npos);
  EXPECT_EQ(contents(svg).find("gain_deg_per_v"), std::string::npos);
  EXPECT_NE(contents(svg).find("date, UTC"), std::string::npos);
  const auto png = dir_->file("drift.png");
  run = gravitas(
      with_db({"plot", "drift", "--joint", "1", "--param", "offset", "--out", png.string()}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_png(png);
  const auto residual = dir_->file("residual.svg");
  run = gravitas(with_db(
      {"plot", "drift", "--joint", "1", "--param", "residual", "--out", residual.string()}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_svg(residual);
  const auto convergence_svg = dir_->file("conv.svg");
  run = gravitas(
      with_db({"plot", "convergence", "300", "--joint", "2", "--out", convergence_svg.string()}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_svg(convergence_svg);
  // The legend names the estimates (daemon/report/trace_names.hpp), not p1, p2, ...
  EXPECT_NE(contents(convergence_svg).find("inertia"), std::string::npos);
  EXPECT_NE(contents(convergence_svg).find("poly_c0"), std::string::npos);
  const auto convergence_png = dir_->file("conv.png");
  run = gravitas(with_db(
      {"plot", "convergence", "300", "--phase", "offset", "--out", convergence_png.string()}));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_png(convergence_png);
}

TEST_F(HistoryCli, PlotRefusesWhatItCannotDraw) {
  auto run = gravitas(with_db({"plot", "drift", "--joint", "2", "--out", "x.pdf"}));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find(".svg or .png"), std::string::npos) << run.err;
  run = gravitas(
      with_db({"plot", "drift", "--joint", "5", "--out", dir_->file("none.svg").string()}));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("nothing to plot"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("none.svg")));
  run = gravitas(with_db(
      {"plot", "convergence", "1", "--phase", "warp", "--out", dir_->file("c.svg").string()}));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("it has:"), std::string::npos) << run.err;
}

TEST_F(HistoryCli, BadArgumentsAreRefusedWithAReason) {
  auto run = gravitas(with_db({"history", "--since", "last tuesday"}));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("ISO 8601"), std::string::npos) << run.err;
  run = gravitas(with_db({"history", "--device", "six-dof-7"}));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("known devices: two-link"), std::string::npos) << run.err;
  run = gravitas(with_db({"history", "--format", "xml"}));
  EXPECT_NE(run.exit_code, 0);
  run = gravitas(with_db({"history", "--joint", "0"}));
  EXPECT_NE(run.exit_code, 0);
  run = gravitas({});
  EXPECT_NE(run.exit_code, 0);
  for (const auto& command : std::vector<std::vector<std::string>>{{"history"},
                                                                   {"show"},
                                                                   {"drift"},
                                                                   {"faults"},
                                                                   {"plot", "drift"},
                                                                   {"plot", "convergence"}}) {
    auto arguments = command;
    arguments.push_back("--help");
    run = gravitas(arguments);
    EXPECT_EQ(run.exit_code, 0) << command.back();
    EXPECT_NE(run.out.find("--db"), std::string::npos) << command.back();
  }
  run = gravitas({"plot", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("convergence"), std::string::npos);
}

TEST_F(HistoryCli, MissingCorruptForeignAndNewerDatabasesFailClearly) {
  const auto check = [](const std::filesystem::path& path, const std::string& expected) {
    SCOPED_TRACE(path.string());
    for (const char* command : {"history", "drift", "faults"}) {
      const auto run = run_process(kGravitas, {command, "--db", path.string()});
      EXPECT_EQ(run.exit_code, 1) << command;
      EXPECT_NE(run.err.find("gravitas: error: "), std::string::npos) << run.err;
      EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
      EXPECT_TRUE(run.out.empty() || run.out.find("cycle") == std::string::npos);
    }
  };
  TempDir bad;
  check(bad.file("missing.db"), "does not exist");
  EXPECT_FALSE(std::filesystem::exists(bad.file("missing.db")));
  {
    std::ofstream garbage(bad.file("garbage.db"), std::ios::binary);
    std::mt19937 rng(5);
    for (int i = 0; i < 10000; ++i) {
      garbage.put(static_cast<char>(rng() & 0xff));
    }
  }
  check(bad.file("garbage.db"), "not a SQLite database");
  {
    daemon::store::Connection foreign(bad.file("foreign.db"),
                                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    foreign.execute("CREATE TABLE invoices(id INTEGER PRIMARY KEY)", "t");
  }
  check(bad.file("foreign.db"), "not a gravitas history");
  {
    (void)daemon::store::HistoryWriter::open_writer(bad.file("newer.db"));
    daemon::store::Connection raw(bad.file("newer.db"), SQLITE_OPEN_READWRITE);
    raw.execute("PRAGMA user_version = 42", "t");
  }
  check(bad.file("newer.db"), "newer than this gravitas");
  std::ofstream(bad.file("empty.db")).close();
  check(bad.file("empty.db"), "is empty");
}

TEST_F(HistoryCli, DatabaseComesFromTheEnvironmentWhenNoFlagIsGiven) {
  auto run = run_process(kGravitas, {"history", "--format", "json", "--limit", "1"},
                         {{"GRAVITAS_DB", db_.string()}, {"STATE_DIRECTORY", ""}});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out).size(), 1U);
  TempDir state;
  std::filesystem::copy_file(db_, state.file("history.db"));
  run = run_process(kGravitas, {"faults", "--format", "json"},
                    {{"GRAVITAS_DB", ""}, {"STATE_DIRECTORY", state.path().string()}});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out).size(), 2U);
}

TEST_F(HistoryCli, AnOperatorWithoutWriteAccessCanRead) {
  const std::string setpriv = "/usr/bin/setpriv";
  if (geteuid() != 0 || !std::filesystem::exists(setpriv)) {
    GTEST_SKIP() << "needs root and setpriv to run the CLI as user nobody";
  }
  TempDir shared;
  std::filesystem::permissions(shared.path(), std::filesystem::perms(0755));
  const auto path = shared.file("history.db");
  {
    auto history = store::HistoryWriter::open_writer(path);
    (void)fill_history(history, {.cycles = 20});
  }
  const std::vector<std::string> as_nobody{"--reuid=65534", "--regid=65534", "--clear-groups",
                                           kGravitas};
  const auto before = contents(path);
  auto arguments = as_nobody;
  for (const char* argument : {"history", "--db", path.c_str(), "--format", "json"}) {
    arguments.emplace_back(argument);
  }
  auto run = run_process(setpriv, arguments);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out).size(), 40U);
  EXPECT_EQ(contents(path), before);
  // A WAL file whose side files are gone cannot be read without write access: say so.
  std::filesystem::remove(path.string() + "-shm");
  std::filesystem::remove(path.string() + "-wal");
  run = run_process(setpriv, arguments);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("-shm is missing"), std::string::npos) << run.err;
}

TEST_F(HistoryCli, ReadingNeverChangesTheDatabaseFile) {
  ASSERT_FALSE(std::filesystem::exists(db_.string() + "-wal") &&
               std::filesystem::file_size(db_.string() + "-wal") > 0);
  const auto before = contents(db_);
  for (const auto& arguments : std::vector<std::vector<std::string>>{
           {"history", "--format", "json"},
           {"history", "--format", "csv", "--joint", "1"},
           {"show", "5", "--format", "json"},
           {"drift"},
           {"faults", "--open"},
           {"plot", "drift", "--joint", "2", "--out", dir_->file("ro.svg").string()}}) {
    const auto run = gravitas(with_db(arguments));
    EXPECT_EQ(run.exit_code, 0) << arguments.front() << ": " << run.err;
  }
  EXPECT_EQ(contents(db_), before);
}

TEST_F(HistoryCli, ReadersNeverFailWhileAWriterCommits) {
  TempDir busy;
  const auto path = busy.file("busy.db");
  {
    auto history = store::HistoryWriter::open_writer(path);
    (void)fill_history(history, {.cycles = 50, .trace_points = 40});
  }
  const pid_t writer = fork();
  ASSERT_GE(writer, 0);
  if (writer == 0) {
    int code = 0;
    try {
      auto history = store::HistoryWriter::open_writer(path);
      for (int i = 0; i < 400; ++i) {
        (void)fill_history(history, {.cycles = 1,
                                     .first_start_unix_s = 1.8e9 + i,
                                     .seed = static_cast<std::uint64_t>(i) + 7,
                                     .trace_points = 200});
      }
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  // Two kinds of reader: an in-process connection looping over queries, and the CLI binary.
  auto reader = store::HistoryReader::open_reader(path);
  std::int64_t last_count = 0;
  int loops = 0;
  int cli_runs = 0;
  int status = 0;
  while (waitpid(writer, &status, WNOHANG) == 0) {
    ASSERT_NO_THROW({
      const auto count = reader.cycle_count();
      EXPECT_GE(count, last_count);
      last_count = count;
      const auto rows = reader.history({.joint = 1, .limit = 20});
      EXPECT_EQ(rows.size(), 20U);
      const auto newest = reader.cycle(rows.back().cycle);
      ASSERT_TRUE(newest.has_value());
      EXPECT_EQ(newest->result.joints.size(), 2U);
      (void)reader.drift({.joint = 1, .parameters = {store::DriftParameter::kGain}});
    });
    ++loops;
    if (loops % 5 == 0) {
      const auto run = run_process(
          kGravitas, {"history", "--db", path.string(), "--format", "jsonl", "--limit", "10"});
      EXPECT_EQ(run.exit_code, 0) << run.err;
      EXPECT_EQ(lines(run.out).size(), 10U);
      ++cli_runs;
    }
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the writer failed";
  EXPECT_GT(loops, 20);
  EXPECT_GT(cli_runs, 3);
  EXPECT_EQ(reader.cycle_count(), 450);
  std::cout << "reader loop: " << loops << " in-process loops and " << cli_runs
            << " CLI runs while the writer committed 400 cycles\n";
}

}  // namespace
}  // namespace gravitas::test
