#include "daemon/cli/output_format.hpp"

#include <atomic>
#include <charconv>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace gravitas::daemon::cli {

void add_format_option(CLI::App& command, std::string& target,
                       const std::vector<std::string>& choices) {
  target = choices.front();
  std::string list;
  for (const auto& choice : choices) {
    list += (list.empty() ? "" : "|") + choice;
  }
  command.add_option("--format", target, "Output format: " + list)
      ->check(CLI::IsMember(choices))
      ->capture_default_str();
}

OutputFormat parse_output_format(const std::string& name) {
  if (name == "table") return OutputFormat::kTable;
  if (name == "csv") return OutputFormat::kCsv;
  if (name == "json") return OutputFormat::kJson;
  if (name == "jsonl") return OutputFormat::kJsonl;
  throw std::invalid_argument("unknown format '" + name + "' (expected table, csv, json or jsonl)");
}

namespace {
std::atomic<TimeZone> output_zone{TimeZone::kUtc};
}

void set_output_time_zone(TimeZone zone) { output_zone.store(zone); }

void add_time_zone_options(CLI::App& command) {
  auto* utc = command.add_flag_callback(
      "--utc", [] { set_output_time_zone(TimeZone::kUtc); },
      "Print times in UTC, e.g. 2026-12-13T03:21:55Z (the default)");
  auto* local = command.add_flag_callback(
      "--local", [] { set_output_time_zone(TimeZone::kLocal); },
      "Print times in the local time zone with its offset, e.g. 2026-12-13T04:21:55+01:00");
  utc->excludes(local);
}

std::string iso_time(double unix_s) {
  if (output_zone.load() == TimeZone::kUtc || !std::isfinite(unix_s)) {
    return iso_utc(unix_s);
  }
  const auto seconds = static_cast<std::time_t>(std::floor(unix_s));
  std::tm local{};
  localtime_r(&seconds, &local);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S%z", &local);
  std::string text = buffer;  // ...+0100: ISO 8601's extended form wants +01:00
  if (text.size() >= 5) {
    text.insert(text.size() - 2, ":");
  }
  return text;
}

std::string iso_utc(double unix_s) {
  if (!std::isfinite(unix_s)) {
    return "-";
  }
  const auto seconds = static_cast<std::time_t>(std::floor(unix_s));
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

nlohmann::json json_time(double unix_s) {
  return std::isfinite(unix_s) ? nlohmann::json(iso_time(unix_s)) : nlohmann::json(nullptr);
}

nlohmann::json json_time(const std::optional<double>& unix_s) {
  return unix_s ? json_time(*unix_s) : nlohmann::json(nullptr);
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) {
    return {};
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return {buffer, result.ptr};
}

std::string csv_text(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) {
    return value;
  }
  std::string quoted = "\"";
  for (const char c : value) {
    quoted += c;
    if (c == '"') {
      quoted += '"';
    }
  }
  return quoted + "\"";
}

void write_csv_row(std::ostream& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) {
      out << ',';
    }
    out << fields[i];
  }
  out << '\n';
}

JsonRecordWriter::JsonRecordWriter(std::ostream& out, OutputFormat format)
    : out_(&out), array_(format == OutputFormat::kJson) {
  if (format != OutputFormat::kJson && format != OutputFormat::kJsonl) {
    throw std::invalid_argument("JsonRecordWriter needs json or jsonl");
  }
  if (array_) {
    *out_ << '[';
  }
}

void JsonRecordWriter::write(const nlohmann::json& record) {
  // A stored string that is not valid UTF-8 must not make the whole listing fail.
  write_text(record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

void JsonRecordWriter::write_text(std::string_view record) {
  if (array_) {
    *out_ << (first_ ? "\n" : ",\n");
  }
  *out_ << record;
  if (!array_) {
    *out_ << '\n';
  }
  first_ = false;
}

void JsonRecordWriter::finish() { *out_ << (array_ ? (first_ ? "]\n" : "\n]\n") : ""); }

}  // namespace gravitas::daemon::cli
