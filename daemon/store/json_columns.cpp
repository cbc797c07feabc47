#include "daemon/store/json_columns.hpp"

#include <sqlite3.h>

#include <cmath>

namespace gravitas::daemon::store {

using nlohmann::json;

std::string numbers_json(const std::vector<double>& values) {
  json array = json::array();
  for (const double value : values) {
    array.push_back(std::isfinite(value) ? json(value) : json(nullptr));
  }
  return array.dump();
}

std::vector<double> parse_numbers(const std::string& text, const Connection& connection,
                                  const std::string& what) {
  const json array = json::parse(text, nullptr, false);
  if (!array.is_array()) {
    throw StoreError("history database " + connection.path().string() + ": " + what +
                         " is not a JSON array (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  std::vector<double> values;
  values.reserve(array.size());
  for (const auto& value : array) {
    values.push_back(value.is_number() ? value.get<double>() : estimator::kNotAvailable);
  }
  return values;
}

json parse_json_column(const std::string& text, const Connection& connection,
                       const std::string& what) {
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded()) {
    throw StoreError("history database " + connection.path().string() + ": " + what +
                         " is not valid JSON (the file was edited or is corrupt)",
                     SQLITE_CORRUPT);
  }
  return value;
}

std::vector<FaultHypothesis> read_hypotheses(const std::string& text, const Connection& connection,
                                             const std::string& what) {
  const json array = parse_json_column(text, connection, what);
  const auto damaged = [&] {
    return StoreError("history database " + connection.path().string() + ": " + what +
                          " is not an array of {kind, confidence} objects (the file was edited "
                          "or is corrupt)",
                      SQLITE_CORRUPT);
  };
  if (!array.is_array()) {
    throw damaged();
  }
  std::vector<FaultHypothesis> hypotheses;
  for (const auto& hypothesis : array) {
    if (!hypothesis.is_object()) {
      throw damaged();
    }
    const auto kind = hypothesis.find("kind");
    const auto confidence = hypothesis.find("confidence");
    if ((kind != hypothesis.end() && !kind->is_string()) ||
        (confidence != hypothesis.end() && !confidence->is_number())) {
      throw damaged();
    }
    hypotheses.push_back({kind != hypothesis.end() ? kind->get<std::string>() : std::string(),
                          confidence != hypothesis.end() ? confidence->get<double>() : 0.0});
  }
  return hypotheses;
}

}  // namespace gravitas::daemon::store
