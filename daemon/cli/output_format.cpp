#include "daemon/cli/output_format.hpp"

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
  return std::isfinite(unix_s) ? nlohmann::json(iso_utc(unix_s)) : nlohmann::json(nullptr);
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
