#pragma once
// The machine-readable output formats of the history CLI (a stable contract, docs/STORE.md):
//   json   one JSON array, one element per line
//   jsonl  one JSON object per line, nothing else
//   csv    RFC 4180 quoting, LF line ends: a header row, then one row per record; "not available"
//   is an empty field table  aligned text for people (not a contract)
// Times are printed as ISO 8601, in UTC by default ("2026-12-13T03:21:55Z") or, with --local, in
// the local time zone with its offset ("2026-12-13T04:21:55+01:00"), in every format; next to
// the exact Unix seconds where a format has them.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace gravitas::daemon::cli {

enum class OutputFormat { kTable, kCsv, kJson, kJsonl };

/// Registers `--format` with the given choices (the first is the default).
void add_format_option(CLI::App& command, std::string& target,
                       const std::vector<std::string>& choices);
[[nodiscard]] OutputFormat parse_output_format(const std::string& name);

/// The zone printed times are in (a process-wide choice made by --utc / --local).
enum class TimeZone { kUtc, kLocal };
void set_output_time_zone(TimeZone zone);
/// Registers `--utc` (the default) and `--local` on a command that prints times.
void add_time_zone_options(CLI::App& command);

/// ISO 8601 UTC with second resolution; "-" for a non-finite time.
[[nodiscard]] std::string iso_utc(double unix_s);
/// ISO 8601 in the chosen zone (iso_utc, or local time with a +HH:MM offset); "-" when not
/// finite.
[[nodiscard]] std::string iso_time(double unix_s);
/// JSON string of iso_time, or null when not finite / absent.
[[nodiscard]] nlohmann::json json_time(double unix_s);
[[nodiscard]] nlohmann::json json_time(const std::optional<double>& unix_s);

/// Shortest text that reads back as the same double; empty when not finite.
[[nodiscard]] std::string csv_number(double value);
/// The field quoted when it holds a comma, quote or line break.
[[nodiscard]] std::string csv_text(const std::string& value);
void write_csv_row(std::ostream& out, const std::vector<std::string>& fields);

/// Writes records as a JSON array (one per line) or as JSON lines.
class JsonRecordWriter {
 public:
  JsonRecordWriter(std::ostream& out, OutputFormat format);
  void write(const nlohmann::json& record);
  /// Precondition: `record` is the compact text of one JSON object.
  void write_text(std::string_view record);
  /// Closes the array; precondition: called once, after the last record.
  void finish();

 private:
  std::ostream* out_;
  bool array_;
  bool first_ = true;
};

}  // namespace gravitas::daemon::cli
