#include "daemon/dds/health_msg.hpp"

#include <string>

#include "estimator/joint_status.hpp"
#include "plant/fault.hpp"

namespace gravitas::daemon::dds {
namespace {

gravitas::msg::Estimate estimate(const char* name, double value, const estimator::Interval& ci) {
  gravitas::msg::Estimate e;
  e.name(name);
  e.value(value);
  e.ci95_low(ci[0]);
  e.ci95_high(ci[1]);
  return e;
}

gravitas::msg::Estimate estimate(const char* name, double value) {
  return estimate(name, value, {estimator::kNotAvailable, estimator::kNotAvailable});
}

void add_result(gravitas::msg::JointHealth& out, const estimator::JointResult& joint) {
  out.calibration_status(std::string(estimator::joint_status_name(joint.status)));
  out.failure_cause(std::string(estimator::to_string(joint.cause)));
  auto& estimates = out.estimates();
  estimates.push_back(estimate("gain_deg_per_v", joint.gain_deg_per_v, joint.gain_ci95_deg_per_v));
  estimates.push_back(estimate("offset_deg", joint.offset_deg, joint.offset_ci95_deg));
  estimates.push_back(estimate("gravity_moment_n_m", joint.gravity_moment_n_m));
  estimates.push_back(estimate("inertia_kg_m2", joint.inertia_kg_m2));
  estimates.push_back(estimate("coulomb_friction_n_m", joint.coulomb_friction_n_m));
  estimates.push_back(
      estimate("viscous_friction_n_m_s_per_rad", joint.viscous_friction_n_m_s_per_rad));
  estimates.push_back(estimate("torque_residual_rms_n_m", joint.torque_residual_rms_n_m));
  estimates.push_back(estimate("converged_after_s", joint.converged_after_s));
  estimates.push_back(estimate("max_current_fraction", joint.max_current_fraction));
  estimates.push_back(estimate("reversal_distortion", joint.reversal_distortion));
}

}  // namespace

std::vector<gravitas::msg::JointHealth> to_msg(const diagnostics::DeviceHealth& health,
                                               const HealthStamp& stamp,
                                               const std::vector<estimator::JointResult>& results,
                                               std::string_view store_state) {
  std::vector<gravitas::msg::JointHealth> out;
  for (const diagnostics::JointHealth& joint : health.joints) {
    gravitas::msg::JointHealth sample;
    sample.device_id(health.device_id);
    sample.joint(static_cast<std::uint16_t>(joint.joint));
    sample.model(std::string(stamp.model));
    sample.cycle(stamp.cycle);
    sample.stamp_ns(stamp.stamp_ns);
    sample.calibration_status("error");
    sample.failure_cause("none");
    for (const auto& result : results) {
      if (result.joint == joint.joint) add_result(sample, result);
    }
    sample.level(static_cast<std::uint8_t>(joint.level));
    sample.message(joint.message);
    for (const auto& h : joint.hypotheses) {
      gravitas::msg::FaultHypothesis hypothesis;
      hypothesis.kind(std::string(plant::to_string(h.kind)));
      hypothesis.confidence(h.confidence);
      hypothesis.joint(static_cast<std::uint16_t>(h.joint));
      hypothesis.evidence(diagnostics::describe(h.evidence));
      sample.hypotheses().push_back(std::move(hypothesis));
    }
    if (joint.trend) {
      gravitas::msg::ParameterTrend trend;
      trend.parameter(joint.trend->parameter);
      trend.slope_per_cycle(joint.trend->slope_per_cycle);
      trend.sigma_per_cycle(joint.trend->sigma_per_cycle);
      trend.cycles_to_limit(joint.trend->cycles_to_limit.value_or(estimator::kNotAvailable));
      sample.trend().push_back(std::move(trend));
    }
    sample.store_state(std::string(store_state));
    out.push_back(std::move(sample));
  }
  return out;
}

std::string_view level_name(std::uint8_t level) {
  const auto known = diagnostics::level_from_wire(level);
  return known ? diagnostics::to_string(*known) : std::string_view("UNKNOWN");
}

}  // namespace gravitas::daemon::dds
