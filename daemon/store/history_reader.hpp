#pragma once
// Reading the SQLite history of calibration cycles, health verdicts and fault events. Any number
// of readers (the `gravitas` CLI) share one file in WAL mode with its one writer (gravitasd,
// history_writer.hpp); a reader sees the data as of the last commit and never waits for the
// writer's lock.
//
// A HistoryReader is one connection: use it from one thread at a time. Open one per thread.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "daemon/store/connection.hpp"
#include "daemon/store/drift.hpp"
#include "daemon/store/records.hpp"

namespace gravitas::daemon::store {

struct StoreOptions {
  /// How long a statement waits for a lock held by another connection before failing.
  std::chrono::milliseconds busy_timeout{10000};
  /// Traces are downsampled to at most this many points per (phase, joint) series, keeping the
  /// first and last; 0 keeps every point. Used by writers only.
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

class HistoryReader {
 public:
  /// Opens an existing database read-only (SQLITE_OPEN_READONLY and query_only): the file is
  /// never modified and no write lock is ever taken. Refuses a missing, empty, foreign, corrupt
  /// or newer database with a StoreError saying what to do. Older schema versions are readable:
  /// what a version lacks reads as empty (no faults, no verdicts, NULL columns).
  static HistoryReader open_reader(const std::filesystem::path& path,
                                   const StoreOptions& options = {});

  HistoryReader(HistoryReader&&) noexcept;
  HistoryReader& operator=(HistoryReader&&) noexcept;
  ~HistoryReader();

  /// True for a reader; false for a HistoryWriter, whose connection also reads.
  [[nodiscard]] bool read_only() const { return read_only_; }
  [[nodiscard]] int schema_version() const { return schema_version_; }
  [[nodiscard]] const std::filesystem::path& path() const { return connection_.path(); }
  /// The raw connection, for PRAGMA checks in tests and tools.
  [[nodiscard]] const Connection& connection() const { return connection_; }

  [[nodiscard]] std::vector<DeviceRecord> devices() const;
  [[nodiscard]] std::int64_t cycle_count() const;
  /// Streams matching joint results oldest first (by cycle start, then device, then joint).
  void for_each_history_row(const HistoryFilter& filter,
                            const std::function<void(const HistoryRow&)>& visit) const;
  [[nodiscard]] std::vector<HistoryRow> history(const HistoryFilter& filter) const;
  [[nodiscard]] std::optional<StoredCycle> cycle(CycleId id, bool with_trace = true) const;
  /// Ordered by opening time, then id.
  [[nodiscard]] std::vector<FaultEvent> faults(const FaultFilter& filter) const;
  /// Ordered by time, then id.
  [[nodiscard]] std::vector<HealthVerdict> verdicts(const VerdictFilter& filter) const;
  /// One trend per (device, joint, parameter), ordered by device, joint, parameter.
  [[nodiscard]] std::vector<DriftTrend> drift(const DriftRequest& request) const;
  /// PRAGMA integrity_check: "ok" or the problems found. Reads the whole file.
  [[nodiscard]] std::string integrity_check() const;

 protected:
  HistoryReader(Connection connection, bool read_only, int schema_version, StoreOptions options);

  Connection connection_;
  bool read_only_ = true;
  int schema_version_ = 0;
  StoreOptions options_;
};

}  // namespace gravitas::daemon::store
