// The conventions every executable follows (daemon/program/program.hpp, docs/CLI.md), checked
// on the real binaries: --version and --help exit 0, usage errors exit 2, a mistyped subcommand
// gets a suggestion, range errors name the bound, --utc/--local choose the zone of printed
// times, and every command that prints rows has csv, json and jsonl.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "daemon/store/history_writer.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/process.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::test {
namespace {

using nlohmann::json;

const std::string kGravitas = GRAVITAS_CLI_PATH;
const std::string kGravitasd = GRAVITASD_PATH;
const std::string kHarness = GRAVITAS_HARNESS_PATH;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) out.push_back(line);
  return out;
}

class Conventions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = dir_->file("history.db").string();
    auto history = daemon::store::HistoryWriter::open_writer(db_);
    // Cycle 1 starts at 2026-03-01T12:00:00Z (Unix 1772366400).
    (void)fill_history(history, {.cycles = 3, .first_start_unix_s = 1772366400.0, .seed = 4});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // A zone without tzdata: five and a half hours east of UTC.
  static ProcessResult gravitas(const std::vector<std::string>& arguments) {
    return run_process(kGravitas, arguments, {{"TZ", "IST-5:30"}});
  }
  static inline TempDir* dir_ = nullptr;
  static inline std::string db_;
};

TEST_F(Conventions, VersionAndHelpExitZeroOnEveryExecutable) {
  for (const auto& [program, name] : std::vector<std::pair<std::string, std::string>>{
           {kGravitas, "gravitas"}, {kGravitasd, "gravitasd"}, {kHarness, "gravitas-harness"}}) {
    const auto version = run_process(program, {"--version"});
    EXPECT_EQ(version.exit_code, 0) << name << version.err;
    // "NAME 0.1.0" or "NAME 0.1.0 (git DESCRIBE)", one line.
    EXPECT_TRUE(std::regex_match(
        version.out, std::regex(name + " [0-9]+\\.[0-9]+\\.[0-9]+( \\(git [^)]+\\))?\n")))
        << version.out;
    const auto help = run_process(program, {"--help"});
    EXPECT_EQ(help.exit_code, 0) << name;
    EXPECT_NE(help.out.find("--version"), std::string::npos) << help.out;
  }
  EXPECT_EQ(run_process(kGravitas, {"history", "--help"}).exit_code, 0);
}

TEST_F(Conventions, UsageErrorsExitTwo) {
  EXPECT_EQ(run_process(kGravitas, {}).exit_code, 2);
  EXPECT_EQ(run_process(kGravitas, {"history", "--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(run_process(kGravitas, {"history", "--format", "yaml"}).exit_code, 2);
  EXPECT_EQ(run_process(kGravitas, {"show"}).exit_code, 2);  // CYCLE is required
  EXPECT_EQ(run_process(kGravitas, {"rebaseline"}).exit_code, 2);
  EXPECT_EQ(run_process(kGravitasd, {"--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(run_process(kGravitasd, {"--config", dir_->file("missing.toml")}).exit_code, 2);
  EXPECT_EQ(run_process(kHarness, {}).exit_code, 2);
  EXPECT_EQ(run_process(kHarness, {"run", "--jobs", "0", "x.toml"}).exit_code, 2);
  // A runtime error is not a usage error.
  EXPECT_EQ(run_process(kGravitas, {"history", "--db", dir_->file("missing.db")}).exit_code, 1);
}

TEST_F(Conventions, MistypedSubcommandGetsTheClosestName) {
  const auto typo = run_process(kGravitas, {"histroy"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.err, "gravitas: unknown subcommand \"histroy\"; did you mean \"history\"?\n");
  const auto nested = run_process(kGravitas, {"plot", "drfit", "--joint", "1"});
  EXPECT_EQ(nested.exit_code, 2);
  EXPECT_EQ(nested.err, "gravitas plot: unknown subcommand \"drfit\"; did you mean \"drift\"?\n");
  const auto harness = run_process(kHarness, {"smaple"});
  EXPECT_EQ(harness.exit_code, 2);
  EXPECT_NE(harness.err.find("did you mean \"sample\"?"), std::string::npos) << harness.err;
  // Nothing close: the list instead of a wild guess.
  const auto far = run_process(kGravitas, {"frobnicate"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("unknown subcommand \"frobnicate\"; the subcommands are "),
            std::string::npos)
      << far.err;
  EXPECT_NE(far.err.find("history"), std::string::npos);
}

TEST_F(Conventions, RangeErrorsNameTheBoundReadably) {
  for (const auto& arguments :
       std::vector<std::vector<std::string>>{{"history", "--db", db_, "--joint", "0"},
                                             {"drift", "--db", db_, "--threshold", "-1"},
                                             {"faults", "--db", db_, "--joint", "-2"},
                                             {"show", "0", "--db", db_}}) {
    const auto result = gravitas(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments[0];
    // No 309-digit bound: the message is short and says the bound in words.
    EXPECT_FALSE(std::regex_search(result.err, std::regex("[0-9]{12}"))) << result.err;
    EXPECT_TRUE(result.err.find("must be at least") != std::string::npos ||
                result.err.find("must be greater than 0") != std::string::npos)
        << result.err;
  }
  EXPECT_NE(
      gravitas({"history", "--db", db_, "--joint", "0"}).err.find("must be at least 1, not 0"),
      std::string::npos);
}

TEST_F(Conventions, UtcByDefaultLocalOnRequest) {
  const auto first_start = [](const ProcessResult& r) {
    return json::parse(lines(r.out).at(0)).at("started_at").get<std::string>();
  };
  const auto utc = gravitas({"history", "--db", db_, "--format", "jsonl"});
  ASSERT_EQ(utc.exit_code, 0) << utc.err;
  EXPECT_EQ(first_start(utc), "2026-03-01T12:00:00Z");
  EXPECT_EQ(first_start(gravitas({"history", "--db", db_, "--format", "jsonl", "--utc"})),
            "2026-03-01T12:00:00Z");
  const auto local = gravitas({"history", "--db", db_, "--format", "jsonl", "--local"});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_EQ(first_start(local), "2026-03-01T17:30:00+05:30");
  // Tables and the other commands follow the same switch.
  EXPECT_NE(gravitas({"history", "--db", db_, "--local"}).out.find("2026-03-01T17:30:00+05:30"),
            std::string::npos);
  EXPECT_NE(gravitas({"show", "1", "--db", db_, "--local"}).out.find("2026-03-01T17:30:00+05:30"),
            std::string::npos);
  EXPECT_EQ(gravitas({"history", "--db", db_, "--utc", "--local"}).exit_code, 2);
}

TEST_F(Conventions, ShowHasCsvAndJsonlRowsAndCompactJson) {
  const auto csv = gravitas({"show", "2", "--db", db_, "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto rows = lines(csv.out);
  ASSERT_EQ(rows.size(), 3U) << csv.out;  // header + two joints
  EXPECT_EQ(rows[0].rfind("cycle,started_at,started_unix_s,device_id,", 0), 0U) << rows[0];
  EXPECT_EQ(rows[1].rfind("2,2026-03-01T13:00:00Z,", 0), 0U) << rows[1];
  // The same header as `gravitas history --format csv`.
  EXPECT_EQ(lines(gravitas({"history", "--db", db_, "--format", "csv"}).out).at(0), rows[0]);

  const auto jsonl = gravitas({"show", "2", "--db", db_, "--format", "jsonl"});
  ASSERT_EQ(jsonl.exit_code, 0) << jsonl.err;
  const auto objects = lines(jsonl.out);
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(json::parse(objects[1]).at("joint"), 2);
  EXPECT_EQ(json::parse(objects[1]).at("cycle"), 2);

  // One JSON style: compact, one line per record (or per document).
  const auto document = gravitas({"show", "2", "--db", db_, "--format", "json"});
  ASSERT_EQ(document.exit_code, 0);
  EXPECT_EQ(lines(document.out).size(), 1U);
  EXPECT_EQ(json::parse(document.out).at("cycle"), 2);
  const auto array = gravitas({"history", "--db", db_, "--format", "json"});
  EXPECT_EQ(lines(array.out).size(), 2U + 6U);  // [ six rows ]
}

TEST_F(Conventions, CalibrateHasCsvAndJsonl) {
  const auto csv = run_process(kGravitas, {"calibrate", "--format", "csv", "--trials", "2"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto rows = lines(csv.out);
  ASSERT_EQ(rows.size(), 5U) << csv.out;  // header + 2 trials x 2 joints
  EXPECT_EQ(rows[0].rfind("trial,seed,device,method,cycle_status,joint,status,gain_deg_per_v,", 0),
            0U)
      << rows[0];
  EXPECT_EQ(rows[4].rfind("2,2,two-link,default,ok,2,converged,", 0), 0U) << rows[4];
  const auto jsonl = run_process(kGravitas, {"calibrate", "--format", "jsonl"});
  ASSERT_EQ(jsonl.exit_code, 0) << jsonl.err;
  const auto objects = lines(jsonl.out);
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(json::parse(objects[0]).at("joint"), 1);
  EXPECT_EQ(json::parse(objects[0]).at("trial"), 1);
  const auto document = run_process(kGravitas, {"calibrate", "--format", "json"});
  EXPECT_EQ(lines(document.out).size(), 1U);
  EXPECT_EQ(json::parse(document.out).at("joints").size(), 2U);
}

TEST_F(Conventions, DriftPlotOfAShortSpanHasTimesOfDay) {
  const std::string svg = dir_->file("short.svg").string();
  const auto run = gravitas({"plot", "drift", "--db", db_, "--joint", "1", "--out", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream file(svg);
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  // Three hourly cycles from 12:00 UTC: tics are times of day, the label names the date.
  EXPECT_NE(text.find("time of day, UTC (2026-03-01)"), std::string::npos);
  EXPECT_NE(text.find("13:00"), std::string::npos);
  EXPECT_EQ(text.find("2026-03-01<"), std::string::npos);  // no tic reads only the date
}

// `gravitas faults --follow`: the events already stored, then each new one and each change, as
// another process (here the test, as gravitasd would) writes them; SIGINT ends it with status 0.
TEST(FaultsFollow, PrintsNewAndChangedEventsUntilSigint) {
  using std::chrono::milliseconds;
  TempDir dir;
  const std::string db = dir.file("history.db").string();
  auto history = daemon::store::HistoryWriter::open_writer(db);
  const auto cycle = fill_history(history, {.cycles = 2, .first_start_unix_s = 1772366400.0});
  const auto first = history.open_fault({.device_id = "two-link",
                                         .joint = 1,
                                         .kind = "sensor_noise",
                                         .opened_unix_s = 1772366400.0,
                                         .opened_cycle = cycle});
  const std::string out = dir.file("follow.txt").string();
  ChildProcess follow({kGravitas, "faults", "--follow", "--format", "jsonl", "--db", db}, {}, out);
  const auto wait_lines = [&](std::size_t count) {
    for (int i = 0; i < 200 && lines(follow.stderr_text()).size() < count; ++i) {
      std::this_thread::sleep_for(milliseconds(50));
    }
    return lines(follow.stderr_text());
  };
  ASSERT_EQ(wait_lines(1).size(), 1U) << follow.stderr_text();
  const auto second = history.open_fault({.device_id = "two-link",
                                          .joint = 2,
                                          .kind = "sensor_gain",
                                          .opened_unix_s = 1772370000.0,
                                          .opened_cycle = cycle});
  ASSERT_EQ(wait_lines(2).size(), 2U) << follow.stderr_text();
  history.clear_fault(first, 1772373600.0);
  const auto shown = wait_lines(3);
  ASSERT_EQ(shown.size(), 3U) << follow.stderr_text();
  follow.signal(SIGINT);
  EXPECT_EQ(follow.wait(milliseconds(5000)), 0) << follow.stderr_text();
  EXPECT_EQ(json::parse(shown[0]).at("id"), first);
  EXPECT_EQ(json::parse(shown[0]).at("open"), true);
  EXPECT_EQ(json::parse(shown[1]).at("id"), second);
  EXPECT_EQ(json::parse(shown[2]).at("id"), first);
  EXPECT_EQ(json::parse(shown[2]).at("open"), false);
  EXPECT_EQ(lines(follow.stderr_text()).size(), 3U) << follow.stderr_text();
}

}  // namespace
}  // namespace gravitas::test
