// libFuzzer target: the JSON columns the store reads back from SQLite (settings, gravity model,
// polynomial, trace parameters, fault evidence, verdict hypotheses, evidence and trend) and the
// CLI's JSON forms of what was read (daemon/cli/record_json). A real database file holds one
// cycle, one verdict and one fault; each input writes one column (its first byte chooses which,
// modulo kColumns; the rest is the column's text), reads everything back through HistoryReader
// and prints it as the CLI does, then restores the column so every input sees the same file.
// A corrupt column must end in StoreError; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "daemon/cli/record_json.hpp"
#include "daemon/store/history_writer.hpp"
#include "daemon/store/store_error.hpp"
#include "tests/store/random_result.hpp"

namespace {

namespace store = gravitas::daemon::store;
namespace cli = gravitas::daemon::cli;

struct Column {
  const char* table;
  const char* column;
};

// Every JSON column the store parses on reading; the input's first byte picks one.
constexpr Column kColumns[] = {
    {"cycles", "settings_json"},          {"cycles", "gravity_model_json"},
    {"joint_results", "polynomial_json"}, {"trace_points", "parameters_json"},
    {"fault_events", "evidence_json"},    {"health_verdicts", "hypotheses_json"},
    {"health_verdicts", "evidence_json"}, {"health_verdicts", "trend_json"},
};
constexpr std::size_t kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

struct Fixture {
  std::filesystem::path directory;
  std::unique_ptr<store::HistoryWriter> history;
  store::CycleId cycle = 0;
  std::string original[kColumnCount];

  Fixture() {
    // tmpfs when there is one: every input writes the file twice.
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm")
                                           ? "/dev/shm"
                                           : std::filesystem::temp_directory_path();
    std::string pattern = (base / "gravitas-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::abort();
    }
    directory = pattern;
    history = std::make_unique<store::HistoryWriter>(
        store::HistoryWriter::open_writer(directory / "history.db"));
    // The file is scratch: durability costs time and proves nothing here.
    history->connection().execute("PRAGMA synchronous = OFF", "fuzz fixture");
    history->register_device({"left", "two-link", 1.0e9});
    store::CycleRecord record;
    record.device_id = "left";
    record.started_unix_s = 1.0e9;
    record.ended_unix_s = 1.0e9 + 60.0;
    record.settings = {{"interval_s", 10}};
    record.result = gravitas::test::random_result(7, 2, 3);
    cycle = history->insert_cycle(record);
    store::HealthVerdict verdict;
    verdict.device_id = "left";
    verdict.cycle = cycle;
    verdict.time_unix_s = 1.0e9 + 61.0;
    verdict.joint = 1;
    verdict.severity = store::Severity::kWarn;
    verdict.hypotheses = {{"sensor_gain", 0.7}};
    verdict.evidence = {{"z", 3.5}};
    history->insert_verdict(verdict);
    store::FaultEvent fault;
    fault.device_id = "left";
    fault.joint = 1;
    fault.kind = "sensor_gain";
    fault.confidence = 0.7;
    fault.opened_unix_s = 1.0e9 + 61.0;
    fault.opened_cycle = cycle;
    (void)history->open_fault(fault);
    for (std::size_t i = 0; i < kColumnCount; ++i) {
      original[i] = history->connection().query_text(
          std::string("SELECT ") + kColumns[i].column + " FROM " + kColumns[i].table + " LIMIT 1",
          "fuzz fixture");
    }
  }
  ~Fixture() {
    history.reset();
    std::error_code ignored;
    std::filesystem::remove_all(directory, ignored);
  }
  Fixture(const Fixture&) = delete;
  Fixture& operator=(const Fixture&) = delete;

  void write(std::size_t column, std::string_view text) const {
    store::Statement update(history->connection(), std::string("UPDATE ") + kColumns[column].table +
                                                       " SET " + kColumns[column].column + " = ?1");
    update.bind(1, text);
    while (update.step()) {
    }
  }

  void read_everything() const {
    std::string out;
    if (const auto stored = history->cycle(cycle, true)) {
      out += cli::stored_cycle_to_json(*stored, history->verdicts({}), true).dump();
    }
    for (const auto& row : history->history({})) {
      out += cli::history_row_to_json(row).dump();
      cli::append_history_row_json(out, row);
    }
    for (const auto& fault : history->faults({})) {
      out += cli::fault_to_json(fault).dump();
    }
    for (const auto& verdict : history->verdicts({})) {
      out += cli::verdict_to_json(verdict).dump();
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Fixture fixture;
  if (size == 0) {
    return 0;
  }
  const std::size_t column = data[0] % kColumnCount;
  fixture.write(column, std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    fixture.read_everything();
  } catch (const store::StoreError&) {
  }
  fixture.write(column, fixture.original[column]);
  return 0;
}
