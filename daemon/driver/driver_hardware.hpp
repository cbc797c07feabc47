#pragma once
// A device behind a driver plugin, as the estimator sees every device: a
// plant::HardwareInterface. Opens the device at construction and closes it (every joint braked)
// at destruction. Each call is one call through the C table, with no allocation: the 1 kHz loop
// runs through read() and write().

#include <cstdint>
#include <memory>
#include <string>

#include "daemon/calibration/calibration_version.hpp"
#include "daemon/driver/driver_library.hpp"
#include "estimator/calibration_result.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::daemon::driver {

class DriverHardware final : public plant::HardwareInterface {
 public:
  /// Opens the device with `config` (the [[device]] table's driver_config). The description is
  /// the driver's (describe()); when the driver answers GRAVITAS_NOT_SUPPORTED, the file
  /// `description_file` gives it (plant/driver/description_file.hpp: a description, or a model).
  /// Throws std::invalid_argument when the device cannot be opened or described, naming the driver.
  DriverHardware(std::shared_ptr<const DriverLibrary> library, const std::string& config,
                 const std::string& description_file);
  ~DriverHardware() override;
  DriverHardware(const DriverHardware&) = delete;
  DriverHardware& operator=(const DriverHardware&) = delete;

  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return description_;
  }
  plant::ReturnType read(plant::SensorReading& reading) override;
  /// Currents are clipped to [0, the description's current limit] before they reach the driver:
  /// the description's limits hold whatever the caller computed.
  plant::ReturnType write(const plant::MotorCommand& command) override;
  plant::ReturnType lock(int joint) override;
  plant::ReturnType unlock(int joint) override;
  [[nodiscard]] bool is_locked(int joint) const override;
  [[nodiscard]] plant::MotionPermission is_motion_permitted() override;

  /// Hands an accepted calibration (`version`, increasing per device) to the device; a gravity
  /// model of more terms than the ABI carries is never sent in part (kFailed).
  [[nodiscard]] calibration::ApplyStatus apply_calibration(
      const estimator::CalibrationResult& result, std::uint64_t version);

  [[nodiscard]] const DriverLibrary& library() const { return *library_; }
  /// Commands whose currents were clipped to the description's limits (a caller's bug or a
  /// limit tighter than the caller's model).
  [[nodiscard]] std::uint64_t clipped_commands() const { return clipped_; }

 private:
  std::shared_ptr<const DriverLibrary> library_;
  const gravitas_driver_api& api_;
  gravitas_driver* handle_ = nullptr;
  plant::DeviceDescription description_;
  gravitas_sensor_reading reading_{};
  gravitas_motor_command command_{};
  std::uint64_t clipped_ = 0;
};

}  // namespace gravitas::daemon::driver
