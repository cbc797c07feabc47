#pragma once
// The narrow interface between a hand-controller (real or simulated) and everything above it.
// A real device driver implements exactly this; the simulator in this folder is one
// implementation. Nothing outside plant/ may include simulator internals.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "plant/device_description.hpp"

namespace gravitas::plant {

/// Result of a hardware call, in the style of ros2_control's return_type.
enum class ReturnType : std::uint8_t {
  kOk,     ///< the call did what it was asked
  kError,  ///< the call was refused (bad argument, broken device); nothing changed
  /// Motion is no longer permitted (an operator took the device over): nothing was sent, and the
  /// caller must lock every joint and end what it was doing.
  kNotPermitted,
};

/// Whether the device may be moved now, as its operator-present or handle sensor says.
struct MotionPermission {
  bool permitted = true;
  std::string reason;  ///< why not, for people (empty when permitted)
};

/// Per-channel validity of one ADC sample.
enum class ChannelStatus : std::uint8_t {
  kOk,
  kSaturated,  ///< the analog value was outside the ADC span; the reading is clipped
  kInvalid,    ///< the reading is not a finite number (dead channel, converter fault)
};

/// One 1 kHz sample of every joint's analog sensors, as the ADC delivered it.
/// Units are sensor units: volts, and volts per second for the differentiator (its output voltage
/// divided by its known gain). Converting to angles is the estimator's business.
struct SensorReading {
  double time_s = 0.0;           ///< device time of the sample
  JointVector position_v;        ///< joint position sensor voltage, size joint_count()
  JointVector velocity_v_per_s;  ///< analog differentiator output, size joint_count()
  std::array<ChannelStatus, kMaxJoints> position_status{};
  std::array<ChannelStatus, kMaxJoints> velocity_status{};
};

/// Motor currents for the next period. Each joint is driven pull-pull by two motors: motor A's
/// tendon pulls the joint towards increasing sensor voltage, motor B's towards decreasing.
/// Tendons cannot push, so only non-negative currents are useful; the drive clips each current
/// to the motor's current limit and reports nothing about it (the sensor sees the effect).
struct MotorCommand {
  JointVector current_a_amp;  ///< motor A (pulls towards +q), size joint_count()
  JointVector current_b_amp;  ///< motor B (pulls towards -q), size joint_count()
};

/// The hardware interface. Preconditions: joint indices are 0-based and < joint_count(); vectors
/// have size joint_count(). A call that violates them returns kError and changes nothing.
class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;

  /// What a driver knows about the device without measuring it (datasheet, CAD, joint limits).
  [[nodiscard]] virtual const DeviceDescription& description() const = 0;
  [[nodiscard]] int joint_count() const { return description().joint_count(); }
  /// Sampling period (1 ms for the hand-controllers modelled here).
  [[nodiscard]] double period_s() const { return description().period_s; }

  /// Latest sample of all sensors.
  virtual ReturnType read(SensorReading& reading) = 0;
  /// Apply currents for the next period (zero-order hold). On the simulator, this advances the
  /// device by one period; a real driver returns when the command has been latched.
  virtual ReturnType write(const MotorCommand& command) = 0;
  /// Engage / release the brake of one joint. A locked joint holds its angle and stops at once.
  virtual ReturnType lock(int joint) = 0;
  virtual ReturnType unlock(int joint) = 0;
  [[nodiscard]] virtual bool is_locked(int joint) const = 0;
  /// Asked before a calibration moves a joint; not in the 1 kHz loop (a device taken over during
  /// a cycle says so through write()). Devices with no such sensor are always permitted.
  [[nodiscard]] virtual MotionPermission is_motion_permitted() { return {}; }

 protected:
  HardwareInterface() = default;
  HardwareInterface(const HardwareInterface&) = default;
  HardwareInterface& operator=(const HardwareInterface&) = default;
};

}  // namespace gravitas::plant
