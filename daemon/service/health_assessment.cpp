#include "daemon/service/health_assessment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "daemon/report/joint_status_name.hpp"

namespace gravitas::daemon::service {

namespace {

constexpr std::uint8_t kOk = 0;
constexpr std::uint8_t kWarn = 1;
constexpr std::uint8_t kError = 2;
constexpr std::uint8_t kStale = 3;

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

double half_width(const estimator::Interval& ci) { return 0.5 * (ci[1] - ci[0]); }

std::string format(const char* pattern, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace

std::vector<gravitas::msg::JointHealth> assess_cycle(const DeviceConfig& device,
                                                     const estimator::CalibrationResult& result,
                                                     std::uint64_t cycle, std::int64_t stamp_ns,
                                                     const Thresholds& thresholds) {
  std::vector<gravitas::msg::JointHealth> out;
  for (const auto& joint : result.joints) {
    gravitas::msg::JointHealth health;
    health.device_id(device.id);
    health.joint(static_cast<std::uint16_t>(joint.joint));
    health.model(result.device);
    health.cycle(cycle);
    health.stamp_ns(stamp_ns);
    health.calibration_status(std::string(report::joint_status_name(joint.status)));
    health.failure_cause(std::string(estimator::to_string(joint.cause)));
    auto& estimates = health.estimates();
    estimates.push_back(
        estimate("gain_deg_per_v", joint.gain_deg_per_v, joint.gain_ci95_deg_per_v));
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

    std::uint8_t level = kOk;
    std::string message = "converged";
    switch (joint.status) {
      case estimator::JointStatus::kConverged: {
        const double gain_hw_percent =
            100.0 * half_width(joint.gain_ci95_deg_per_v) / std::abs(joint.gain_deg_per_v);
        const double offset_hw_deg = half_width(joint.offset_ci95_deg);
        if (joint.max_current_fraction > thresholds.max_current_fraction_warn) {
          level = kWarn;
          message = format(
              "converged, but peak current at %.0f %% of the limit (warn above %.0f %%)",
              100.0 * joint.max_current_fraction, 100.0 * thresholds.max_current_fraction_warn);
        } else if (gain_hw_percent > thresholds.gain_ci95_halfwidth_warn_percent) {
          level = kWarn;
          message = format("converged, but gain uncertain: +/-%.3f %% (warn above %.3f %%)",
                           gain_hw_percent, thresholds.gain_ci95_halfwidth_warn_percent);
        } else if (offset_hw_deg > thresholds.offset_ci95_halfwidth_warn_deg) {
          level = kWarn;
          message = format("converged, but offset uncertain: +/-%.3f deg (warn above %.3f deg)",
                           offset_hw_deg, thresholds.offset_ci95_halfwidth_warn_deg);
        } else if (!std::isfinite(joint.gain_deg_per_v) || !std::isfinite(joint.offset_deg)) {
          level = kError;
          message = "converged without finite gain and offset: result not usable";
        }
        break;
      }
      case estimator::JointStatus::kUnobservable:
        level = kWarn;
        message = "unobservable: " + joint.reason;
        break;
      case estimator::JointStatus::kNotConverged:
      case estimator::JointStatus::kDiverged:
      case estimator::JointStatus::kSaturated:
        level = kError;
        message = std::string("self-test failed: ") +
                  std::string(report::joint_status_name(joint.status)) +
                  (joint.reason.empty() ? "" : ": " + joint.reason);
        break;
    }
    health.level(level);
    health.message(message);
    out.push_back(std::move(health));
  }
  return out;
}

void apply_diagnostics(std::vector<gravitas::msg::JointHealth>& health,
                       const diagnostics::DeviceHealth& verdict) {
  for (auto& joint : health) {
    for (const auto& diag : verdict.joints) {
      if (diag.joint != joint.joint()) {
        continue;
      }
      const auto level = static_cast<std::uint8_t>(diag.level);
      if (level > joint.level() || (level == joint.level() && level > kOk)) {
        joint.level(level);
        if (!diag.message.empty()) {
          joint.message(diag.message);
        }
      }
      joint.hypotheses().clear();
      for (const auto& h : diag.hypotheses) {
        gravitas::msg::FaultHypothesis out;
        out.kind(h.kind);
        out.confidence(h.confidence);
        out.joint(static_cast<std::uint16_t>(h.joint));
        std::string evidence;
        for (const auto& e : h.evidence) {
          evidence += (evidence.empty() ? "" : "; ") + e.statistic + " = " +
                      format("%.3g (threshold %.3g)", e.value, e.threshold);
        }
        out.evidence(evidence);
        joint.hypotheses().push_back(std::move(out));
      }
      joint.trend().clear();
      if (diag.trend) {
        gravitas::msg::ParameterTrend trend;
        trend.parameter(diag.trend->parameter);
        trend.slope_per_cycle(diag.trend->slope_per_cycle);
        trend.sigma_per_cycle(diag.trend->sigma_per_cycle);
        trend.cycles_to_limit(diag.trend->cycles_to_limit.value_or(estimator::kNotAvailable));
        joint.trend().push_back(std::move(trend));
      }
    }
  }
}

std::vector<gravitas::msg::JointHealth> mark_stale(std::vector<gravitas::msg::JointHealth> health,
                                                   const std::string& reason,
                                                   std::int64_t stamp_ns) {
  for (auto& joint : health) {
    joint.level(kStale);
    joint.message(reason);
    joint.stamp_ns(stamp_ns);
  }
  return health;
}

std::string_view store_state_name(StoreState state) {
  switch (state) {
    case StoreState::kOk:
      return "ok";
    case StoreState::kFull:
      return "full";
    case StoreState::kIoError:
      return "io_error";
    case StoreState::kBusy:
      return "busy";
    case StoreState::kFailing:
      break;
  }
  return "failing";
}

std::vector<gravitas::msg::JointHealth> mark_store(std::vector<gravitas::msg::JointHealth> health,
                                                   const StoreStatus& store) {
  const std::string name(store_state_name(store.state));
  for (auto& joint : health) {
    joint.store_state(name);
    if (store.state != StoreState::kOk) {
      joint.level(std::max(joint.level(), kError));
      joint.message("history not stored (store " + name + ", " + std::to_string(store.queued) +
                    " cycle(s) waiting): " + joint.message());
    }
  }
  return health;
}

std::vector<gravitas::msg::JointHealth> mark_device_error(
    const DeviceConfig& device, std::vector<gravitas::msg::JointHealth> last, int joints,
    std::uint64_t cycle, const std::string& reason, std::int64_t stamp_ns) {
  if (last.empty()) {
    // No verdict yet: one record per joint, or the device as a whole (joint 0) when its model
    // could not be loaded and its joints are not known.
    for (int j = joints > 0 ? 1 : 0; j <= std::max(joints, 0); ++j) {
      gravitas::msg::JointHealth joint;
      joint.device_id(device.id);
      joint.joint(static_cast<std::uint16_t>(j));
      joint.model(device.model);
      joint.calibration_status("error");
      joint.failure_cause("none");
      joint.store_state("ok");
      last.push_back(std::move(joint));
    }
  }
  for (auto& joint : last) {
    joint.level(kError);
    joint.message(reason);
    joint.cycle(cycle);
    joint.stamp_ns(stamp_ns);
  }
  return last;
}

}  // namespace gravitas::daemon::service
