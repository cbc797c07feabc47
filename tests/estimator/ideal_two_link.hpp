#pragma once
// TEST FIXTURE ONLY: a small ideal planar two-link device behind plant::HardwareInterface, for
// testing the estimator's logic without the real simulator. Rigid links, Coulomb and viscous
// joint friction, Gaussian sensor noise, a first-order differentiator, brakes. Acceptance figures
// never come from here: they come from plant::SimulatedHand.

#include <Eigen/Core>
#include <random>

#include "plant/hardware_interface.hpp"

namespace gravitas::estimator::testing {

struct IdealTwoLinkTruth {
  double gain_deg_per_v[2] = {-7.638, -9.052};
  double offset_deg[2] = {-17.544, 26.299};
  double link1_length_m = 0.15;
  double mass_kg[2] = {0.30, 0.20};
  double com_m[2] = {0.07, 0.06};
  double com_angle_rad[2] = {0.0, 0.08};
  double inertia_kg_m2[2] = {6e-4, 4e-4};  ///< about the COM, plus reflected rotor
  double coulomb_n_m[2] = {0.02, 0.015};
  double viscous_n_m_s[2] = {0.004, 0.003};
  double position_noise_v = 1e-3;
  double velocity_noise_v_per_s = 0.02;
  double differentiator_hz = 150.0;
};

class IdealTwoLink final : public plant::HardwareInterface {
 public:
  IdealTwoLink(const IdealTwoLinkTruth& truth, std::uint64_t seed);
  [[nodiscard]] const plant::DeviceDescription& description() const override { return desc_; }
  plant::ReturnType read(plant::SensorReading& reading) override;
  plant::ReturnType write(const plant::MotorCommand& command) override;
  plant::ReturnType lock(int joint) override;
  plant::ReturnType unlock(int joint) override;
  [[nodiscard]] bool is_locked(int joint) const override { return locked_[joint]; }
  [[nodiscard]] const IdealTwoLinkTruth& truth() const { return truth_; }
  /// Freezes the position channel of `joint` from now on (stuck sensor).
  void stick(int joint) { stuck_[joint] = true; }

 private:
  IdealTwoLinkTruth truth_;
  plant::DeviceDescription desc_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double theta_[2] = {0.0, 0.0};
  double omega_[2] = {0.0, 0.0};
  double qdot_filtered_[2] = {0.0, 0.0};
  bool locked_[2] = {false, false};
  bool stuck_[2] = {false, false};
  double stuck_value_[2] = {0.0, 0.0};
  double time_s_ = 0.0;
};

}  // namespace gravitas::estimator::testing
