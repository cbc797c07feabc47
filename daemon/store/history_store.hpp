#pragma once
// The SQLite history of calibration cycles, health verdicts and fault events. One
// writer (gravitasd) and any number of readers (the `gravitas` CLI) share one file in WAL mode.
//
// Durability: journal_mode=WAL with synchronous=FULL, so every committed cycle is on stable
// storage when insert_cycle() returns and survives a process crash or a power loss; see
// docs/STORE.md for the reasoning. Foreign keys are enforced; busy_timeout makes a connection
// wait for a briefly busy peer instead of failing.
//
// A HistoryStore is one connection: use it from one thread at a time. The retention worker and
// every reader open their own.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "daemon/store/connection.hpp"
#include "daemon/store/drift.hpp"
#include "daemon/store/records.hpp"
#include "daemon/store/retention.hpp"
#include "daemon/store/transaction.hpp"

namespace gravitas::daemon::store {

struct StoreOptions {
  /// How long a statement waits for a lock held by another connection before failing.
  std::chrono::milliseconds busy_timeout{10000};
  /// Traces are downsampled to at most this many points per (phase, joint) series, keeping the
  /// first and last; 0 keeps every point.
  int max_trace_points_per_series = 1000;
};

struct DriftRequest {
  std::optional<std::string> device_id{};    ///< every device when empty
  std::optional<int> joint{};                ///< every joint when empty
  std::vector<DriftParameter> parameters{};  ///< every parameter when empty
  std::optional<double> since_unix_s{};
  std::optional<double> until_unix_s{};
  DriftSettings settings{};
};

class HistoryStore {
 public:
  /// Opens (creating if needed) and migrates the database for writing. Refuses a foreign SQLite
  /// file, a database newer than this binary, and a missing parent directory (StoreError).
  static HistoryStore open_writer(const std::filesystem::path& path,
                                  const StoreOptions& options = {});
  /// Opens an existing database read-only (SQLITE_OPEN_READONLY and query_only): the file is
  /// never modified and no write lock is ever taken. Refuses a missing, empty, foreign, corrupt
  /// or newer database with a StoreError saying what to do. Older schema versions are readable.
  static HistoryStore open_reader(const std::filesystem::path& path,
                                  const StoreOptions& options = {});

  HistoryStore(HistoryStore&&) noexcept;
  HistoryStore& operator=(HistoryStore&&) noexcept;
  ~HistoryStore();

  [[nodiscard]] bool read_only() const { return read_only_; }
  [[nodiscard]] int schema_version() const { return schema_version_; }
  [[nodiscard]] const std::filesystem::path& path() const { return connection_.path(); }
  /// The raw connection, for PRAGMA checks in tests and tools.
  [[nodiscard]] const Connection& connection() const { return connection_; }

  /// Runs `body` in one transaction (nested calls become savepoints): everything it writes is
  /// committed together or, if it throws, not at all.
  template <class Body>
  decltype(auto) in_transaction(Body&& body) {
    require_writable("a transaction");
    Transaction transaction(connection_);
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      transaction.commit();
    } else {
      auto result = body();
      transaction.commit();
      return result;
    }
  }

  // Writing. Each call is atomic on its own; group calls with in_transaction().
  /// Records a device before its first cycle (insert_cycle does this itself); verdicts and
  /// fault events need a known device. Throws StoreError if the id is known with another model.
  void register_device(const DeviceRecord& device);
  RunId begin_run(const RunInfo& run);
  void end_run(RunId run, double ended_unix_s);
  /// Stores a whole cycle (device, cycle, every joint result, the downsampled trace) in one
  /// transaction. Throws std::invalid_argument for a malformed record (no device, non-finite or
  /// reversed times, joint numbers not 1-based or repeated), StoreError for database failures.
  CycleId insert_cycle(const CycleRecord& record);
  VerdictId insert_verdict(const HealthVerdict& verdict);
  FaultId open_fault(const FaultEvent& event);
  /// Raises (or lowers) the level of an open fault and records the new evidence.
  void escalate_fault(FaultId fault, Severity severity, double time_unix_s, double confidence,
                      const nlohmann::json& evidence);
  void clear_fault(FaultId fault, double time_unix_s, std::optional<CycleId> cycle = {});
  /// Applies `policy` in short batches (one transaction each). Safe to run from a second
  /// connection while the daemon writes. Stops between batches once `*cancel` is true.
  RetentionReport apply_retention(const RetentionPolicy& policy, double now_unix_s,
                                  const std::atomic<bool>* cancel = nullptr);
  /// PRAGMA optimize: refreshes planner statistics where they are stale (cheap; run on close).
  void optimize();

  // Reading.
  [[nodiscard]] std::vector<DeviceRecord> devices() const;
  [[nodiscard]] std::int64_t cycle_count() const;
  /// Streams matching joint results oldest first (by cycle start, then device, then joint).
  void for_each_history_row(const HistoryFilter& filter,
                            const std::function<void(const HistoryRow&)>& visit) const;
  [[nodiscard]] std::vector<HistoryRow> history(const HistoryFilter& filter) const;
  [[nodiscard]] std::optional<StoredCycle> cycle(CycleId id, bool with_trace = true) const;
  [[nodiscard]] std::vector<FaultEvent> faults(const FaultFilter& filter) const;
  [[nodiscard]] std::vector<HealthVerdict> verdicts(const VerdictFilter& filter) const;
  /// One trend per (device, joint, parameter), ordered by device, joint, parameter.
  [[nodiscard]] std::vector<DriftTrend> drift(const DriftRequest& request) const;
  /// PRAGMA integrity_check: "ok" or the problems found. Reads the whole file.
  [[nodiscard]] std::string integrity_check() const;

 private:
  HistoryStore(Connection connection, bool read_only, int schema_version, StoreOptions options);
  void require_writable(const char* what) const;
  [[nodiscard]] std::int64_t device_ref(const std::string& device_id, const std::string& model,
                                        double seen_unix_s);
  [[nodiscard]] std::optional<std::int64_t> find_device_ref(const std::string& device_id) const;
  void insert_trace(CycleId cycle, const std::vector<estimator::TracePoint>& trace,
                    std::int64_t& stored);

  Connection connection_;
  bool read_only_ = true;
  int schema_version_ = 0;
  StoreOptions options_;
};

}  // namespace gravitas::daemon::store
