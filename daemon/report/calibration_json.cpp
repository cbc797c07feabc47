#include "daemon/report/calibration_json.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimator/joint_status.hpp"

namespace gravitas::daemon::report {

namespace {

using estimator::CalibrationResult;
using estimator::Interval;
using estimator::JointResult;
using estimator::kNotAvailable;
using estimator::TracePoint;
using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("calibration JSON: " + where + ": " + what);
}

const json& member(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) {
    fail(where, "expected an object");
  }
  const auto found = object.find(key);
  if (found == object.end()) {
    fail(where, std::string("missing key '") + key + "'");
  }
  return *found;
}

double read_number(const json& value, const std::string& where) {
  if (value.is_null()) {
    return kNotAvailable;
  }
  if (!value.is_number()) {
    fail(where, "expected a number or null, got " + std::string(value.type_name()));
  }
  return value.get<double>();
}

double required_number(const json& object, const char* key, const std::string& where) {
  return read_number(member(object, key, where), where + "." + key);
}

double optional_number(const json& object, const char* key, const std::string& where) {
  const auto found = object.find(key);
  return found == object.end() ? kNotAvailable : read_number(*found, where + "." + key);
}

std::string read_string(const json& value, const std::string& where) {
  if (!value.is_string()) {
    fail(where, "expected a string, got " + std::string(value.type_name()));
  }
  return value.get<std::string>();
}

std::string optional_string(const json& object, const char* key, const std::string& where) {
  const auto found = object.find(key);
  return found == object.end() ? std::string() : read_string(*found, where + "." + key);
}

int read_int(const json& value, const std::string& where) {
  if (!value.is_number_integer()) {
    fail(where, "expected an integer, got " + std::string(value.type_name()));
  }
  const auto wide = value.get<std::int64_t>();
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    fail(where, "integer out of range");
  }
  return static_cast<int>(wide);
}

/// 0 (not available) when the key is missing or null.
int optional_int(const json& object, const char* key, const std::string& where) {
  const auto found = object.find(key);
  return found == object.end() || found->is_null() ? 0 : read_int(*found, where + "." + key);
}

Interval read_interval(const json& value, const std::string& where) {
  if (value.is_null()) {
    return {kNotAvailable, kNotAvailable};
  }
  if (!value.is_array() || value.size() != 2) {
    fail(where, "expected [low, high] or null");
  }
  return {read_number(value[0], where + "[0]"), read_number(value[1], where + "[1]")};
}

std::vector<double> read_numbers(const json& value, const std::string& where) {
  if (!value.is_array()) {
    fail(where, "expected an array of numbers");
  }
  std::vector<double> numbers;
  numbers.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    numbers.push_back(read_number(value[i], where + "[" + std::to_string(i) + "]"));
  }
  return numbers;
}

json interval_to_json(const Interval& interval) {
  return json::array({number_or_null(interval[0]), number_or_null(interval[1])});
}

json numbers_to_json(const std::vector<double>& numbers) {
  json array = json::array();
  for (const double value : numbers) {
    array.push_back(number_or_null(value));
  }
  return array;
}

}  // namespace

json number_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json joint_to_json(const JointResult& joint) {
  json out{
      {"joint", joint.joint},
      {"status", estimator::joint_status_name(joint.status)},
      {"cause", estimator::to_string(joint.cause)},
      {"reason", joint.reason},
      {"gain_deg_per_v", number_or_null(joint.gain_deg_per_v)},
      {"offset_deg", number_or_null(joint.offset_deg)},
      {"gain_ci95_deg_per_v", interval_to_json(joint.gain_ci95_deg_per_v)},
      {"offset_ci95_deg", interval_to_json(joint.offset_ci95_deg)},
      {"converged_after_s", number_or_null(joint.converged_after_s)},
      {"gravity_moment_n_m", number_or_null(joint.gravity_moment_n_m)},
      {"inertia_kg_m2", number_or_null(joint.inertia_kg_m2)},
      {"coulomb_friction_n_m", number_or_null(joint.coulomb_friction_n_m)},
      {"viscous_friction_n_m_s_per_rad", number_or_null(joint.viscous_friction_n_m_s_per_rad)},
      {"polynomial", numbers_to_json(joint.polynomial)},
      {"torque_residual_rms_n_m", number_or_null(joint.torque_residual_rms_n_m)},
      {"max_current_fraction", number_or_null(joint.max_current_fraction)},
      {"reversal_distortion", number_or_null(joint.reversal_distortion)},
      {"true_gain_deg_per_v", number_or_null(joint.true_gain_deg_per_v)},
      {"true_offset_deg", number_or_null(joint.true_offset_deg)},
  };
  // The run's own standard errors where the run produced them (the store does not keep them).
  if (std::isfinite(joint.gain_se_deg_per_v) && joint.gain_se_dof > 0) {
    out["gain_se_deg_per_v"] = joint.gain_se_deg_per_v;
    out["gain_se_dof"] = joint.gain_se_dof;
  }
  if (std::isfinite(joint.offset_se_deg) && joint.offset_se_dof > 0) {
    out["offset_se_deg"] = joint.offset_se_deg;
    out["offset_se_dof"] = joint.offset_se_dof;
  }
  return out;
}

json trace_point_to_json(const TracePoint& point) {
  return json{{"time_s", number_or_null(point.time_s)},
              {"joint", point.joint},
              {"phase", point.phase},
              {"parameters", numbers_to_json(point.parameters)}};
}

json to_json(const CalibrationResult& result, const JsonOptions& options) {
  json joints = json::array();
  for (const auto& joint : result.joints) {
    joints.push_back(joint_to_json(joint));
  }
  json object{{"device", result.device},
              {"seed", result.seed},
              {"method", result.method},
              {"status", result.status},
              {"sim_time_s", number_or_null(result.sim_time_s)},
              {"wall_time_s", number_or_null(result.wall_time_s)},
              {"joints", std::move(joints)}};
  object["gravity_model"] = gravity_model_to_json(result.gravity_model);
  if (result.interrupted) {
    object["interruption"] = {{"kind", estimator::to_string(result.interruption)},
                              {"reason", result.interruption_reason},
                              {"at_s", number_or_null(result.interrupted_at_s)}};
  }
  if (options.include_trace) {
    json trace = json::array();
    for (const auto& point : result.trace) {
      trace.push_back(trace_point_to_json(point));
    }
    object["trace"] = std::move(trace);
  }
  return object;
}

json gravity_model_to_json(const std::vector<estimator::GravityTerm>& terms) {
  json out = json::array();
  for (const auto& term : terms) {
    out.push_back(json{{"joint", term.joint},
                       {"direction", json::array({number_or_null(term.direction[0]),
                                                  number_or_null(term.direction[1]),
                                                  number_or_null(term.direction[2])})},
                       {"first_moment_kg_m", number_or_null(term.first_moment_kg_m)}});
  }
  return out;
}

std::vector<estimator::GravityTerm> gravity_model_from_json(const json& value,
                                                            const std::string& where) {
  if (!value.is_array()) {
    fail(where, "expected an array");
  }
  std::vector<estimator::GravityTerm> terms;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const json& item = value[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    estimator::GravityTerm term;
    term.joint = read_int(member(item, "joint", at), at + ".joint");
    const std::vector<double> direction =
        read_numbers(member(item, "direction", at), at + ".direction");
    if (direction.size() != 3) {
      fail(at + ".direction", "expected three numbers");
    }
    term.direction = {direction[0], direction[1], direction[2]};
    term.first_moment_kg_m = required_number(item, "first_moment_kg_m", at);
    terms.push_back(term);
  }
  return terms;
}

JointResult joint_from_json(const json& object) {
  const std::string where = "joint";
  JointResult joint;
  joint.joint = read_int(member(object, "joint", where), where + ".joint");
  const std::string at = "joints[joint " + std::to_string(joint.joint) + "]";
  try {
    joint.status =
        estimator::parse_joint_status(read_string(member(object, "status", at), at + ".status"));
  } catch (const std::invalid_argument& error) {
    fail(at + ".status", error.what());
  }
  // Results written before the cause was recorded have none: "none".
  if (const std::string cause = optional_string(object, "cause", at); !cause.empty()) {
    const auto parsed = estimator::failure_cause_from_string(cause);
    if (!parsed) fail(at + ".cause", "unknown failure cause '" + cause + "'");
    joint.cause = *parsed;
  }
  joint.reason = optional_string(object, "reason", at);
  joint.gain_deg_per_v = required_number(object, "gain_deg_per_v", at);
  joint.offset_deg = required_number(object, "offset_deg", at);
  joint.gain_ci95_deg_per_v =
      read_interval(member(object, "gain_ci95_deg_per_v", at), at + ".gain_ci95_deg_per_v");
  joint.offset_ci95_deg =
      read_interval(member(object, "offset_ci95_deg", at), at + ".offset_ci95_deg");
  // Results written before the run's own standard errors were recorded have none.
  joint.gain_se_deg_per_v = optional_number(object, "gain_se_deg_per_v", at);
  joint.offset_se_deg = optional_number(object, "offset_se_deg", at);
  joint.gain_se_dof = optional_int(object, "gain_se_dof", at);
  joint.offset_se_dof = optional_int(object, "offset_se_dof", at);
  joint.converged_after_s = required_number(object, "converged_after_s", at);
  joint.gravity_moment_n_m = required_number(object, "gravity_moment_n_m", at);
  joint.inertia_kg_m2 = required_number(object, "inertia_kg_m2", at);
  joint.coulomb_friction_n_m = required_number(object, "coulomb_friction_n_m", at);
  joint.viscous_friction_n_m_s_per_rad =
      required_number(object, "viscous_friction_n_m_s_per_rad", at);
  if (const auto found = object.find("polynomial"); found != object.end()) {
    joint.polynomial = read_numbers(*found, at + ".polynomial");
  }
  joint.torque_residual_rms_n_m = required_number(object, "torque_residual_rms_n_m", at);
  joint.max_current_fraction = optional_number(object, "max_current_fraction", at);
  joint.reversal_distortion = optional_number(object, "reversal_distortion", at);
  joint.true_gain_deg_per_v = required_number(object, "true_gain_deg_per_v", at);
  joint.true_offset_deg = required_number(object, "true_offset_deg", at);
  return joint;
}

TracePoint trace_point_from_json(const json& object) {
  const std::string where = "trace point";
  TracePoint point;
  point.time_s = required_number(object, "time_s", where);
  point.joint = read_int(member(object, "joint", where), where + ".joint");
  point.phase = read_string(member(object, "phase", where), where + ".phase");
  point.parameters = read_numbers(member(object, "parameters", where), where + ".parameters");
  return point;
}

CalibrationResult calibration_from_json(const json& object) {
  const std::string where = "result";
  CalibrationResult result;
  result.device = read_string(member(object, "device", where), "device");
  const json& seed = member(object, "seed", where);
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
    fail("seed", "expected a non-negative integer");
  }
  result.seed = seed.get<std::uint64_t>();
  result.method = optional_string(object, "method", where);
  result.status = read_string(member(object, "status", where), "status");
  result.sim_time_s = required_number(object, "sim_time_s", where);
  result.wall_time_s = required_number(object, "wall_time_s", where);
  const json& joints = member(object, "joints", where);
  if (!joints.is_array()) {
    fail("joints", "expected an array");
  }
  for (const auto& joint : joints) {
    result.joints.push_back(joint_from_json(joint));
  }
  if (const auto interruption = object.find("interruption"); interruption != object.end()) {
    const std::string at = "interruption";
    const std::string kind = read_string(member(*interruption, "kind", at), at + ".kind");
    const auto parsed = estimator::parse_interruption(kind);
    if (!parsed || *parsed == estimator::Interruption::kNone) {
      fail(at + ".kind", "expected stop_requested, motion_not_permitted or taken_over");
    }
    result.interrupted = true;
    result.interruption = *parsed;
    result.interruption_reason = read_string(member(*interruption, "reason", at), at + ".reason");
    result.interrupted_at_s = required_number(*interruption, "at_s", at);
  }
  if (const auto gravity = object.find("gravity_model"); gravity != object.end()) {
    result.gravity_model = gravity_model_from_json(*gravity, "gravity_model");
  }
  if (const auto trace = object.find("trace"); trace != object.end()) {
    if (!trace->is_array()) {
      fail("trace", "expected an array");
    }
    for (const auto& point : *trace) {
      result.trace.push_back(trace_point_from_json(point));
    }
  }
  return result;
}

}  // namespace gravitas::daemon::report
