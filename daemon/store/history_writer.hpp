#pragma once
// Writing the SQLite history of calibration cycles, health verdicts and fault events. One
// writer (gravitasd, and its retention worker on a second connection) and any number of
// HistoryReaders share one file in WAL mode.
//
// Durability: journal_mode=WAL with synchronous=FULL, so every committed cycle is on stable
// storage when insert_cycle() returns and survives a process crash or a power loss; see
// docs/STORE.md for the reasoning. Foreign keys are enforced; busy_timeout makes a connection
// wait for a briefly busy peer instead of failing.
//
// A HistoryWriter is a HistoryReader whose connection may also write: the daemon reads its own
// recent results back (diagnostics after a restart, re-baselining) on the connection it writes
// with. It is one connection: use it from one thread at a time.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <type_traits>
#include <vector>

#include "daemon/store/history_reader.hpp"
#include "daemon/store/retention.hpp"
#include "daemon/store/transaction.hpp"

namespace gravitas::daemon::store {

class HistoryWriter : public HistoryReader {
 public:
  /// Opens (creating if needed) and migrates the database for writing. Refuses a foreign SQLite
  /// file, a database newer than this binary, and a missing parent directory (StoreError).
  static HistoryWriter open_writer(const std::filesystem::path& path,
                                   const StoreOptions& options = {});

  /// Runs `body` in one transaction (nested calls become savepoints): everything it writes is
  /// committed together or, if it throws, not at all.
  template <class Body>
  decltype(auto) in_transaction(Body&& body) {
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

  // Each call is atomic on its own; group calls with in_transaction().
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

 private:
  HistoryWriter(Connection connection, StoreOptions options);
  [[nodiscard]] std::int64_t device_ref(const std::string& device_id, const std::string& model,
                                        double seen_unix_s);
  /// The key of a recorded device; std::invalid_argument when there is none.
  [[nodiscard]] std::int64_t known_device_ref(const std::string& device_id) const;
  [[nodiscard]] std::int64_t insert_trace(CycleId cycle,
                                          const std::vector<estimator::TracePoint>& trace);
};

}  // namespace gravitas::daemon::store
