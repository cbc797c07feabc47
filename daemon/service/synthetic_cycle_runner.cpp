#include "daemon/service/synthetic_cycle_runner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "diagnostics/measured_models.hpp"
#include "plant/device_loader.hpp"

namespace gravitas::daemon::service {

namespace {

// The paper's Table 1 manual calibration for the two links; the rest of a six-dof plausible.
constexpr std::array<double, 6> kGainDegPerV{-7.638, -9.052, -8.0, -8.5, -9.0, -9.5};
constexpr std::array<double, 6> kOffsetDeg{-17.544, 26.299, 5.0, -3.0, 10.0, -12.0};

class SyntheticCycleRunner final : public CycleRunner {
 public:
  SyntheticCycleRunner(const DaemonConfig& config, const DeviceConfig& device)
      : device_(device),
        joints_(synthetic_joint_count(device)),
        measured_(diagnostics::measured_model(device.model, joints_)),
        cycle_time_(config.synthetic_cycle_time) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t cycle, const std::stop_token& stop,
                                                  const ProgressFn& progress) override {
    std::vector<plant::FaultSpec> faults;
    {
      std::lock_guard lock(mutex_);
      faults = faults_;
    }
    std::mt19937_64 random(device_.seed * 1000003ULL + cycle);
    std::normal_distribution<double> noise(0.0, 1.0);

    const auto start = std::chrono::steady_clock::now();
    const auto end = start + cycle_time_;
    double sim_time_s = 0.0;
    estimator::CalibrationResult result;
    while (std::chrono::steady_clock::now() < end) {
      if (stop.stop_requested()) {
        return std::nullopt;
      }
      sim_time_s += 0.5;
      estimator::TracePoint point;
      point.time_s = sim_time_s;
      point.joint = 1 + static_cast<int>(sim_time_s) % joints_;
      point.phase = "gain";
      point.parameters = {noise(random), noise(random), noise(random)};
      progress(point);
      if (result.trace.size() < 256) {
        result.trace.push_back(point);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (stop.stop_requested()) {
      return std::nullopt;
    }

    result.device = device_.model;
    result.seed = device_.seed;
    result.method = std::string(estimator::to_string(device_.method));
    result.status = "ok";
    result.sim_time_s = sim_time_s;
    for (int j = 0; j < joints_; ++j) {
      const auto index = static_cast<std::size_t>(j);
      estimator::JointResult joint;
      joint.joint = j + 1;
      joint.status = estimator::JointStatus::kConverged;
      double gain = kGainDegPerV[index];
      double offset = kOffsetDeg[index];
      for (const auto& fault : faults) {
        if (fault.joint != j) {
          continue;
        }
        if (fault.kind == plant::FaultKind::kSensorGain) {
          gain *= 1.0 + fault.magnitude;
        } else if (fault.kind == plant::FaultKind::kSensorOffset) {
          offset += fault.magnitude;
        } else if (fault.kind == plant::FaultKind::kSensorStuck ||
                   fault.kind == plant::FaultKind::kTendonBreak) {
          // As the estimator reports them: a stuck reading, a tendon that fails the antagonism
          // test.
          joint.status = estimator::JointStatus::kNotConverged;
          joint.cause = fault.kind == plant::FaultKind::kSensorStuck
                            ? estimator::FailureCause::kSensorStuck
                            : estimator::FailureCause::kTendonAntagonism;
          joint.reason = "synthetic " + std::string(plant::to_string(fault.kind));
          result.status = "failed";
        }
      }
      joint.true_gain_deg_per_v = gain;
      joint.true_offset_deg = offset;
      // A healthy unit's cycle-to-cycle spread is the model's measured one (what diagnostics
      // expect of it); a model nobody measured gets a plausible one.
      const double gain_sd = spread(j, diagnostics::Feature::kGain, 2e-4 * std::abs(gain));
      const double offset_sd = spread(j, diagnostics::Feature::kOffset, 0.01);
      joint.gain_deg_per_v = gain + gain_sd * noise(random);
      joint.offset_deg = offset + offset_sd * noise(random);
      const double gain_hw = std::abs(gain) * 1e-3;
      joint.gain_ci95_deg_per_v = {joint.gain_deg_per_v - gain_hw, joint.gain_deg_per_v + gain_hw};
      joint.offset_ci95_deg = {joint.offset_deg - 0.03, joint.offset_deg + 0.03};
      joint.converged_after_s = 8.0 + noise(random);
      joint.gravity_moment_n_m = 0.12 / (j + 1);
      joint.inertia_kg_m2 = 1.5e-3 / (j + 1);
      joint.coulomb_friction_n_m = 4e-3;
      joint.viscous_friction_n_m_s_per_rad = 1e-4;
      joint.polynomial = {0.0, 0.1, -0.05};
      joint.torque_residual_rms_n_m = 1e-3;
      joint.max_current_fraction = 0.5;
      result.joints.push_back(joint);
    }
    std::lock_guard lock(mutex_);
    calibrated_faults_ = faults;
    calibrated_ = true;
    return result;
  }

  [[nodiscard]] bool can_check() const override {
    std::lock_guard lock(mutex_);
    return calibrated_;
  }

  // A trivial check: a joint fails when a fault arrived (or changed) since the last calibration,
  // with the cause the quick check would give; it passes otherwise.
  std::optional<estimator::CheckResult> run_check(std::uint64_t /*cycle*/,
                                                  const std::stop_token& stop) override {
    std::vector<plant::FaultSpec> faults;
    std::vector<plant::FaultSpec> calibrated;
    {
      std::lock_guard lock(mutex_);
      faults = faults_;
      calibrated = calibrated_faults_;
    }
    const auto end = std::chrono::steady_clock::now() + cycle_time_ / 4;
    while (std::chrono::steady_clock::now() < end) {
      if (stop.stop_requested()) {
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    estimator::CheckResult result;
    result.device = device_.model;
    result.seed = device_.seed;
    result.status = "ok";
    for (int j = 0; j < joints_; ++j) {
      estimator::JointCheck joint;
      joint.joint = j + 1;
      joint.checked = true;
      for (const auto& fault : faults) {
        const bool known = std::any_of(calibrated.begin(), calibrated.end(), [&](const auto& f) {
          return f.kind == fault.kind && f.joint == fault.joint && f.magnitude == fault.magnitude;
        });
        if (fault.joint == j && !known) {
          joint.passed = false;
          joint.cause = check_cause(fault.kind, joint.self_test);
          joint.reason = "synthetic " + std::string(plant::to_string(fault.kind));
        }
      }
      if (!joint.passed) {
        result.status = "failed";
        result.needs_calibration = true;
      }
      result.joints.push_back(joint);
    }
    return result;
  }

  static estimator::CheckCause check_cause(plant::FaultKind kind,
                                           estimator::FailureCause& self_test) {
    switch (kind) {
      case plant::FaultKind::kSensorGain:
        return estimator::CheckCause::kGainChanged;
      case plant::FaultKind::kSensorOffset:
        return estimator::CheckCause::kOffsetChanged;
      case plant::FaultKind::kSensorStuck:
        self_test = estimator::FailureCause::kSensorStuck;
        return estimator::CheckCause::kSelfTest;
      case plant::FaultKind::kTendonBreak:
        self_test = estimator::FailureCause::kTendonAntagonism;
        return estimator::CheckCause::kSelfTest;
      default:
        return estimator::CheckCause::kTorqueChanged;
    }
  }

  /// The measured spread of joint j's feature for this model, or `otherwise`.
  [[nodiscard]] double spread(int j, diagnostics::Feature feature, double otherwise) const {
    if (measured_ == nullptr || measured_->spread.empty()) return otherwise;
    const double sd = measured_->spread[static_cast<std::size_t>(j) * diagnostics::kFeatureCount +
                                        static_cast<std::size_t>(feature)];
    return sd > 0.0 ? sd : otherwise;
  }

  std::string inject_fault(const plant::FaultSpec& fault) override {
    if (fault.joint < 0 || fault.joint >= joints_) {
      return "joint " + std::to_string(fault.joint + 1) + " is not a joint of " + device_.id;
    }
    std::lock_guard lock(mutex_);
    std::erase_if(faults_, [&](const plant::FaultSpec& f) {
      return f.kind == fault.kind && f.joint == fault.joint;
    });
    faults_.push_back(fault);
    return {};
  }

  void clear_faults() override {
    std::lock_guard lock(mutex_);
    faults_.clear();
  }

 private:
  DeviceConfig device_;
  int joints_;
  const diagnostics::MeasuredModel* measured_;  ///< the model's measured spreads, if any
  std::chrono::milliseconds cycle_time_;
  mutable std::mutex mutex_;
  std::vector<plant::FaultSpec> faults_;
  std::vector<plant::FaultSpec> calibrated_faults_;  ///< in effect at the last calibration
  bool calibrated_ = false;
};

}  // namespace

int synthetic_joint_count(const DeviceConfig& device) {
  try {
    return plant::load_device(device.model).description.joint_count();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("device " + device.id + ": " + e.what());
  }
}

std::unique_ptr<CycleRunner> make_synthetic_runner(const DaemonConfig& config,
                                                   const DeviceConfig& device) {
  return std::make_unique<SyntheticCycleRunner>(config, device);
}

}  // namespace gravitas::daemon::service
