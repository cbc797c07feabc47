#pragma once
// The JSON-valued columns of the history (polynomials, traces, settings, evidence, verdict
// hypotheses): writing them, and reading them back with a StoreError (SQLITE_CORRUPT) naming the
// file and the value when a column does not hold what gravitasd wrote.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/store/connection.hpp"
#include "daemon/store/records.hpp"

namespace gravitas::daemon::store {

/// A JSON array of numbers; non-finite values (not available) become null.
[[nodiscard]] std::string numbers_json(const std::vector<double>& values);
/// The inverse of numbers_json: null (or any non-number) reads as estimator::kNotAvailable.
/// `what` names the value in the error ("trace of cycle 4").
[[nodiscard]] std::vector<double> parse_numbers(const std::string& text,
                                                const Connection& connection,
                                                const std::string& what);
[[nodiscard]] nlohmann::json parse_json_column(const std::string& text,
                                               const Connection& connection,
                                               const std::string& what);
/// A verdict's hypotheses column: an array of {"kind": string, "confidence": number} objects.
[[nodiscard]] std::vector<FaultHypothesis> read_hypotheses(const std::string& text,
                                                           const Connection& connection,
                                                           const std::string& what);

}  // namespace gravitas::daemon::store
