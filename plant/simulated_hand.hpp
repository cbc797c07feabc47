#pragma once
// The simulated tendon-driven hand-controller: rigid-body chain, pull-pull tendons with motors,
// analog sensors through a 16-bit ADC, brakes, and fault hooks. Deterministic per seed.

#include <cstdint>
#include <memory>
#include <vector>

#include "plant/device_model.hpp"
#include "plant/fault.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::plant {

/// Physical state of the simulator (for tests, energy checks and traces), joint and motor angles
/// in radians in the joint's own frame.
struct PlantState {
  double time_s = 0.0;
  JointVector theta_rad;
  JointVector theta_dot_rad_per_s;
  JointVector motor_a_rad;  ///< motor A angle, positive reels its tendon in
  JointVector motor_a_rad_per_s;
  JointVector motor_b_rad;
  JointVector motor_b_rad_per_s;
  // Outputs of the transmission at this state (diagnostic, not integrated).
  JointVector tension_a_n;  ///< tendon A tension, >= 0
  JointVector tension_b_n;  ///< tendon B tension, >= 0
};

class SimulatedHand final : public HardwareInterface {
 public:
  /// Starts at rest in the pose `initial_theta_rad` (default: every joint mid-range), tendons at
  /// pretension. Throws std::invalid_argument if the model is invalid.
  SimulatedHand(DeviceModel model, std::uint64_t seed);
  SimulatedHand(DeviceModel model, std::uint64_t seed, const JointVector& initial_theta_rad);
  ~SimulatedHand() override;
  SimulatedHand(SimulatedHand&&) noexcept;
  SimulatedHand& operator=(SimulatedHand&&) noexcept;

  [[nodiscard]] const DeviceDescription& description() const override;
  ReturnType read(SensorReading& reading) override;
  ReturnType write(const MotorCommand& command) override;
  ReturnType lock(int joint) override;
  ReturnType unlock(int joint) override;
  [[nodiscard]] bool is_locked(int joint) const override;

  /// Places every motor at rest where the given constant currents balance its tendon (the state a
  /// drive reaches after holding those currents for a while), leaving the links where they are.
  /// Returns kError for a malformed command.
  ReturnType settle_motors(const MotorCommand& command);

  /// Adds a fault (takes effect per its profile). Throws std::invalid_argument on a bad joint or
  /// magnitude. Faults of the same kind on the same joint replace each other.
  void inject(const FaultSpec& fault);
  void clear_faults();
  [[nodiscard]] const std::vector<FaultSpec>& faults() const;

  [[nodiscard]] const DeviceModel& model() const;
  /// The tendon tensions in it are computed on the first read after a period (they cost a
  /// transmission pass the integration does not need), so even this const call is not for use
  /// from two threads at once.
  [[nodiscard]] const PlantState& state() const;
  /// Sensor calibration currently in effect (includes gain / offset faults): ground truth.
  [[nodiscard]] double true_gain_deg_per_v(int joint) const;
  [[nodiscard]] double true_offset_deg(int joint) const;
  /// Total mechanical energy (kinetic + gravity + tendon elastic), J. Zero potential at theta=0.
  [[nodiscard]] double total_energy_j() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gravitas::plant
