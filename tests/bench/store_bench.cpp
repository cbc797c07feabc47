// History store and CLI query speed: with 1,000,000 stored joint results (166,667
// hourly six-joint cycles, about 19 years), `gravitas history --joint 2 --since "1 year ago"
// --format json` and `gravitas drift --joint 2` should each answer in <= 200 ms.
//
// The database is built once (about a minute) at $GRAVITAS_BENCH_DB, default
// <build>/tests/bench/store_bench.db, and reused while it holds the expected number of rows.
// The CLI benchmarks run the real binary end to end (process start, open, query, formatting,
// writing the output to a file), with a warm page cache.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "daemon/store/history_writer.hpp"
#include "daemon/store/schema.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/random_result.hpp"
#include "tests/store/temp_dir.hpp"

namespace {

namespace store = gravitas::daemon::store;

constexpr int kJoints = 6;
constexpr int kCycles = 166667;  // x 6 joints = 1,000,002 joint results
const std::string kGravitas = GRAVITAS_CLI_PATH;

std::string database_path() {
  if (const char* path = std::getenv("GRAVITAS_BENCH_DB"); path != nullptr && *path != '\0') {
    return path;
  }
  return GRAVITAS_BENCH_DEFAULT_DB;
}

const std::string& database() {
  static const std::string path = [] {
    const std::string file = database_path();
    bool ready = false;
    if (std::filesystem::exists(file)) {
      bool current = false;
      {
        auto reader = store::HistoryReader::open_reader(file);
        ready = reader.cycle_count() == kCycles;
        current = reader.schema_version() == store::kSchemaVersion;
      }
      if (ready && !current) {
        std::cerr << "store_bench: migrating " << file << " to the current schema...\n";
        (void)store::HistoryWriter::open_writer(file);
      }
    }
    if (!ready) {
      std::filesystem::remove(file);
      std::filesystem::remove(file + "-wal");
      std::filesystem::remove(file + "-shm");
      std::cerr << "store_bench: building " << file << " (" << kCycles * kJoints
                << " joint results)...\n";
      auto writer = store::HistoryWriter::open_writer(file);
      const double now = static_cast<double>(std::time(nullptr));
      (void)gravitas::test::fill_history(
          writer, {.cycles = kCycles,
                   .joints = kJoints,
                   .first_start_unix_s = now - 3600.0 * (kCycles - 1),
                   .seed = 2026,
                   .cycles_per_transaction = 2000,
                   .drift = gravitas::test::GainDrift{2, kCycles - 2000, 1e-5},
                   .faults = true});
      writer.optimize();
    }
    return file;
  }();
  return path;
}

/// Runs the CLI with stdout to `out_file`; returns the exit code.
int run_cli(const std::vector<std::string>& arguments, const std::string& out_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<std::string> args{kGravitas};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& arg : args) {
    argv.push_back(arg.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, kGravitas.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    return -1;
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void cli_benchmark(benchmark::State& state, const std::vector<std::string>& arguments) {
  const auto& db = database();
  gravitas::test::TempDir scratch;
  const auto out = scratch.file("out").string();
  auto full = arguments;
  full.push_back("--db");
  full.push_back(db);
  for (auto _ : state) {
    if (run_cli(full, out) != 0) {
      state.SkipWithError("gravitas failed");
      break;
    }
  }
  state.counters["output_bytes"] = static_cast<double>(std::filesystem::file_size(out));
}

void BM_CliHistoryJoint2LastYearJson(benchmark::State& state) {
  cli_benchmark(state, {"history", "--joint", "2", "--since", "1 year ago", "--format", "json"});
}
BENCHMARK(BM_CliHistoryJoint2LastYearJson)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CliDriftJoint2(benchmark::State& state) { cli_benchmark(state, {"drift", "--joint", "2"}); }
BENCHMARK(BM_CliDriftJoint2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CliHistoryJoint2LastYearCsv(benchmark::State& state) {
  cli_benchmark(state, {"history", "--joint", "2", "--since", "1 year ago", "--format", "csv"});
}
BENCHMARK(BM_CliHistoryJoint2LastYearCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CliFaultsOpen(benchmark::State& state) {
  cli_benchmark(state, {"faults", "--open", "--format", "json"});
}
BENCHMARK(BM_CliFaultsOpen)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_QueryHistoryJoint2LastYear(benchmark::State& state) {
  auto reader = store::HistoryReader::open_reader(database());
  const double since = static_cast<double>(std::time(nullptr)) - 365.25 * 86400.0;
  std::size_t rows = 0;
  for (auto _ : state) {
    rows = 0;
    reader.for_each_history_row({.joint = 2, .since_unix_s = since},
                                [&](const store::HistoryRow& row) {
                                  benchmark::DoNotOptimize(row.result.gain_deg_per_v);
                                  ++rows;
                                });
  }
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_QueryHistoryJoint2LastYear)->Unit(benchmark::kMillisecond);

void BM_DriftJoint2AllParameters(benchmark::State& state) {
  auto reader = store::HistoryReader::open_reader(database());
  for (auto _ : state) {
    const auto trends = reader.drift({.joint = 2});
    benchmark::DoNotOptimize(trends.data());
    state.counters["points_per_parameter"] = trends.front().count;
  }
}
BENCHMARK(BM_DriftJoint2AllParameters)->Unit(benchmark::kMillisecond);

void BM_InsertSixDofCycleWithTrace(benchmark::State& state) {
  gravitas::test::TempDir scratch;
  auto writer = store::HistoryWriter::open_writer(scratch.file("insert.db"));
  std::uint64_t seed = 1;
  double start = 1.7e9;
  for (auto _ : state) {
    state.PauseTiming();
    store::CycleRecord record;
    record.result = gravitas::test::random_result(seed++, 6, 3000);
    record.started_unix_s = start;
    record.ended_unix_s = start + 60.0;
    start += 3600.0;
    state.ResumeTiming();
    benchmark::DoNotOptimize(writer.insert_cycle(record));
  }
}
BENCHMARK(BM_InsertSixDofCycleWithTrace)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
