#include "daemon/dds/conversions.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "estimator/joint_status.hpp"

namespace gravitas::daemon::dds {

namespace {

diagnostic_msgs::msg::dds_::KeyValue_ key_value(std::string key, std::string value) {
  diagnostic_msgs::msg::dds_::KeyValue_ kv;
  kv.key(std::move(key));
  kv.value(std::move(value));
  return kv;
}

}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) {
    return "nan";
  }
  std::array<char, 64> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) {
    return "nan";
  }
  return {buffer.data(), end};
}

namespace {

// The fields a joint's calibration sample and its active-calibration sample share (the two IDL
// types name them alike).
template <typename JointMsg>
void set_calibrated(JointMsg& j, const estimator::JointResult& joint) {
  j.joint(static_cast<std::uint16_t>(joint.joint));
  j.status(std::string(estimator::joint_status_name(joint.status)));
  j.gain_deg_per_v(joint.gain_deg_per_v);
  j.offset_deg(joint.offset_deg);
  j.gain_ci95_low_deg_per_v(joint.gain_ci95_deg_per_v[0]);
  j.gain_ci95_high_deg_per_v(joint.gain_ci95_deg_per_v[1]);
  j.offset_ci95_low_deg(joint.offset_ci95_deg[0]);
  j.offset_ci95_high_deg(joint.offset_ci95_deg[1]);
}

}  // namespace

gravitas::msg::CalibrationResult to_msg(const estimator::CalibrationResult& result,
                                        const CycleStamp& stamp) {
  gravitas::msg::CalibrationResult out;
  out.device_id(stamp.device_id);
  out.model(result.device);
  out.cycle(stamp.cycle);
  out.stamp_ns(stamp.stamp_ns);
  out.seed(result.seed);
  out.method(result.method);
  out.status(result.status);
  out.sim_time_s(result.sim_time_s);
  out.wall_time_s(result.wall_time_s);
  for (const auto& joint : result.joints) {
    gravitas::msg::JointCalibration j;
    set_calibrated(j, joint);
    j.cause(std::string(estimator::to_string(joint.cause)));
    j.reason(joint.reason);
    j.converged_after_s(joint.converged_after_s);
    j.gravity_moment_n_m(joint.gravity_moment_n_m);
    j.inertia_kg_m2(joint.inertia_kg_m2);
    j.coulomb_friction_n_m(joint.coulomb_friction_n_m);
    j.viscous_friction_n_m_s_per_rad(joint.viscous_friction_n_m_s_per_rad);
    j.polynomial(joint.polynomial);
    j.torque_residual_rms_n_m(joint.torque_residual_rms_n_m);
    j.max_current_fraction(joint.max_current_fraction);
    j.true_gain_deg_per_v(joint.true_gain_deg_per_v);
    j.true_offset_deg(joint.true_offset_deg);
    out.joints().push_back(std::move(j));
  }
  return out;
}

gravitas::msg::Progress to_msg(const estimator::TracePoint& point, const CycleStamp& stamp) {
  gravitas::msg::Progress out;
  out.device_id(stamp.device_id);
  out.cycle(stamp.cycle);
  out.time_s(point.time_s);
  out.joint(static_cast<std::uint16_t>(point.joint));
  out.phase(point.phase);
  out.parameters(point.parameters);
  return out;
}

diagnostic_msgs::msg::dds_::DiagnosticArray_ to_diagnostics(
    const std::vector<gravitas::msg::JointHealth>& health, std::int64_t stamp_ns) {
  diagnostic_msgs::msg::dds_::DiagnosticArray_ array;
  constexpr std::int64_t kNsPerS = 1000000000;
  array.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / kNsPerS));
  array.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % kNsPerS));
  array.header().frame_id("");
  for (const auto& joint : health) {
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ status;
    status.level(joint.level());
    status.name("gravitas: " + joint.device_id() + " joint " + std::to_string(joint.joint()));
    status.message(joint.message());
    status.hardware_id(joint.device_id());
    auto& values = status.values();
    values.push_back(key_value("model", joint.model()));
    values.push_back(key_value("cycle", std::to_string(joint.cycle())));
    values.push_back(key_value("calibration_status", joint.calibration_status()));
    values.push_back(key_value("failure_cause", joint.failure_cause()));
    values.push_back(key_value("store_state", joint.store_state()));
    for (const auto& estimate : joint.estimates()) {
      values.push_back(key_value(estimate.name(), format_number(estimate.value())));
      values.push_back(
          key_value(estimate.name() + ".ci95_low", format_number(estimate.ci95_low())));
      values.push_back(
          key_value(estimate.name() + ".ci95_high", format_number(estimate.ci95_high())));
    }
    for (const auto& trend : joint.trend()) {
      values.push_back(key_value("trend." + trend.parameter() + ".slope_per_cycle",
                                 format_number(trend.slope_per_cycle())));
      values.push_back(key_value("trend." + trend.parameter() + ".cycles_to_limit",
                                 format_number(trend.cycles_to_limit())));
    }
    for (const auto& hypothesis : joint.hypotheses()) {
      values.push_back(
          key_value("hypothesis." + hypothesis.kind(),
                    format_number(hypothesis.confidence()) + " " + hypothesis.evidence()));
    }
    array.status().push_back(std::move(status));
  }
  return array;
}

gravitas::msg::ActiveCalibration to_msg(const calibration::Active& active) {
  const auto& version = active.calibration;
  gravitas::msg::ActiveCalibration msg;
  msg.device_id(version.device_id);
  msg.version(version.version);
  msg.model(version.model);
  msg.cycle(version.cycle);
  msg.calibrated_ns(version.calibrated_ns);
  msg.activated_ns(active.handover.handed_ns);
  msg.activation(std::string(calibration::to_string(active.handover.activation)));
  msg.applied(std::string(calibration::to_string(active.handover.applied)));
  msg.reason(active.handover.reason);
  for (const auto& joint : version.values.joints) {
    gravitas::msg::CalibratedJoint j;
    set_calibrated(j, joint);
    msg.joints().push_back(std::move(j));
  }
  for (const auto& term : version.values.gravity_model) {
    gravitas::msg::GravityModelTerm t;
    t.joint(static_cast<std::uint16_t>(term.joint));
    t.direction_x(term.direction[0]);
    t.direction_y(term.direction[1]);
    t.direction_z(term.direction[2]);
    t.first_moment_kg_m(term.first_moment_kg_m);
    msg.gravity_model().push_back(std::move(t));
  }
  return msg;
}

}  // namespace gravitas::daemon::dds
