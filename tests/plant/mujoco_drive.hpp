#pragma once
// A device's drive in MuJoCo (drive_mjcf) run like the plant, and the plant's IntegrationAccuracy
// scenario on either simulator: for the drive comparison (mujoco_drive_test.cpp) and the cost
// comparison (tests/bench/mujoco_bench.cpp).

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "mujoco_model.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace gravitas::plant::test {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// The IntegrationAccuracy scenario's controller: gravity compensation plus PD tracking of a
/// 0.7 Hz sine about the start pose (0.4 rad on the arm, 0.1 rad on the wrist), closed on the
/// simulator's true joint state once per sample. Tendons go slack now and then in this run.
class TrackingController {
 public:
  TrackingController(const DeviceModel& m, const JointVector& start)
      : model_(m), chain_(chain_of(m)), start_(start) {}

  void command(std::int64_t sample, const JointVector& theta, const JointVector& theta_dot,
               MotorCommand& out) const {
    const int n = chain_.joint_count;
    const JointVector g = gravity_torque(chain_, theta);
    JointVector tau(n);
    const double phase =
        std::sin(2.0 * std::numbers::pi * 0.7 * static_cast<double>(sample) * 1e-3);
    for (int j = 0; j < n; ++j) {
      const double amplitude = j >= 3 ? 0.1 : 0.4;
      const double kp = j >= 3 ? 0.2 : 2.0;
      tau(j) = g(j) + kp * (start_(j) + amplitude * phase - theta(j)) - 0.025 * kp * theta_dot(j);
    }
    currents_for_torque(model_.description, to_drive_torque(model_, tau), out);
  }

 private:
  const DeviceModel& model_;
  ChainModel chain_;
  JointVector start_;
};

/// MuJoCo's model of the device driven like the plant: write() holds the currents for one
/// sample of k MuJoCo steps.
class MujocoDrive {
 public:
  MujocoDrive(const DeviceModel& m, std::string_view integrator, int steps_per_sample)
      : model_(
            compile_mjcf(drive_mjcf(m, {m.description.period_s / steps_per_sample, integrator}))),
        data_(mj_makeData(model_.get())),
        steps_(steps_per_sample),
        n_(m.description.joint_count()) {
    const SimulatedHand start(m, 1);  // the plant's initial state, motors included
    const PlantState& s = start.state();
    for (int j = 0; j < n_; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const std::string id = std::to_string(j);
      theta_[i] = index(mjOBJ_JOINT, "theta" + id);
      motor_a_[i] = index(mjOBJ_JOINT, "motor_a" + id);
      motor_b_[i] = index(mjOBJ_JOINT, "motor_b" + id);
      current_a_[i] = index(mjOBJ_ACTUATOR, "current_a" + id);
      current_b_[i] = index(mjOBJ_ACTUATOR, "current_b" + id);
      limit_a_[i] = m.joints[i].motor.current_limit_a;
      const double offset = m.description.joints[i].transmission.pretension_n /
                            (m.joints[i].tendon.stiffness_n_per_m *
                             m.description.joints[i].transmission.motor_capstan_radius_m);
      data_->qpos[model_->jnt_qposadr[theta_[i]]] = s.theta_rad(j);
      data_->qpos[model_->jnt_qposadr[motor_a_[i]]] = s.motor_a_rad(j) + offset;
      data_->qpos[model_->jnt_qposadr[motor_b_[i]]] = s.motor_b_rad(j) + offset;
    }
    mj_forward(model_.get(), data_.get());
  }

  void write(const MotorCommand& c) {
    for (int j = 0; j < n_; ++j) {
      const auto i = static_cast<std::size_t>(j);
      data_->ctrl[current_a_[i]] = std::clamp(c.current_a_amp(j), -limit_a_[i], limit_a_[i]);
      data_->ctrl[current_b_[i]] = std::clamp(c.current_b_amp(j), -limit_a_[i], limit_a_[i]);
    }
    for (int k = 0; k < steps_; ++k) mj_step(model_.get(), data_.get());
  }

  [[nodiscard]] double theta(int j) const {
    return data_->qpos[model_->jnt_qposadr[theta_[static_cast<std::size_t>(j)]]];
  }
  [[nodiscard]] double theta_dot(int j) const {
    return data_->qvel[model_->jnt_dofadr[theta_[static_cast<std::size_t>(j)]]];
  }
  /// MuJoCo found the state unstable (it then resets the state).
  [[nodiscard]] bool unstable() const { return data_->warning[mjWARN_BADQACC].number > 0; }

 private:
  int index(mjtObj type, const std::string& name) const {
    return mj_name2id(model_.get(), type, name.c_str());
  }

  MjModelPtr model_;
  MjDataPtr data_;
  int steps_ = 1;
  int n_ = 0;
  std::array<int, kMaxJoints> theta_{}, motor_a_{}, motor_b_{}, current_a_{}, current_b_{};
  std::array<double, kMaxJoints> limit_a_{};
};

/// Joint angles of the scenario, sample after sample (n per sample), with what the MuJoCo
/// model's validity needs from the plant's run.
struct Trajectory {
  std::vector<double> theta_rad;
  double min_tension_n = 1e300;
  bool inside_limits = true;
  bool unstable = false;
};

/// The scenario on the plant for `samples` samples of 1 ms.
[[nodiscard]] Trajectory plant_trajectory(const DeviceModel& m, int samples);

/// The scenario on MuJoCo's model with `steps` steps of `integrator` per sample. Needs
/// `mjcb_passive = add_plant_passive_forces`.
[[nodiscard]] Trajectory mujoco_trajectory(const DeviceModel& m, std::string_view integrator,
                                           int steps, int samples);

/// Worst joint-angle difference, degrees (infinite if either run went unstable).
[[nodiscard]] double worst_deg(const Trajectory& a, const Trajectory& b);

}  // namespace gravitas::plant::test
