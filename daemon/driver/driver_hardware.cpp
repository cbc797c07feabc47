#include "daemon/driver/driver_hardware.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "plant/driver/description_file.hpp"
#include "plant/driver/driver_abi.hpp"

namespace gravitas::daemon::driver {

namespace abi = plant::driver_abi;

namespace {

plant::ReturnType return_of(gravitas_status status) {
  switch (status) {
    case GRAVITAS_OK:
      return plant::ReturnType::kOk;
    case GRAVITAS_NOT_PERMITTED:
      return plant::ReturnType::kNotPermitted;
    default:
      return plant::ReturnType::kError;
  }
}

}  // namespace

DriverHardware::DriverHardware(std::shared_ptr<const DriverLibrary> library,
                               const std::string& config, const std::string& description_file)
    : library_(std::move(library)), api_(library_->api()) {
  const std::string who = "driver " + library_->path();
  std::array<char, 512> error{};
  const gravitas_status opened = api_.open(config.c_str(), &handle_, error.data(), error.size());
  error.back() = '\0';
  if (opened != GRAVITAS_OK || handle_ == nullptr) {
    throw std::invalid_argument(
        who + " could not open the device: " +
        (error[0] != '\0' ? std::string(error.data()) : "status " + std::to_string(opened)));
  }
  try {
    gravitas_device_description described{};
    const gravitas_status status = api_.describe(handle_, &described);
    if (status == GRAVITAS_OK) {
      description_ = abi::from_abi(described);
    } else if (status == GRAVITAS_NOT_SUPPORTED && !description_file.empty()) {
      description_ = plant::driver_abi::load_description_file(description_file);
    } else if (status == GRAVITAS_NOT_SUPPORTED) {
      throw std::invalid_argument(
          "it does not describe the device: give its description file (or a device model) as "
          "`description` in the [[device]] table (docs/DRIVERS.md, \"A description file\")");
    } else {
      throw std::invalid_argument("describe failed with status " + std::to_string(status));
    }
  } catch (const std::invalid_argument& e) {
    api_.close(handle_);
    throw std::invalid_argument(who + ": " + e.what());
  }
}

DriverHardware::~DriverHardware() { api_.close(handle_); }

plant::ReturnType DriverHardware::read(plant::SensorReading& reading) {
  const gravitas_status status = api_.read(handle_, &reading_);
  if (status != GRAVITAS_OK) return return_of(status);
  abi::from_abi(reading_, joint_count(), reading);
  return plant::ReturnType::kOk;
}

plant::ReturnType DriverHardware::write(const plant::MotorCommand& command) {
  const int n = joint_count();
  if (command.current_a_amp.size() != n || command.current_b_amp.size() != n) {
    return plant::ReturnType::kError;
  }
  bool clipped = false;
  for (int j = 0; j < n; ++j) {
    const double limit =
        description_.joints[static_cast<std::size_t>(j)].transmission.current_limit_a;
    const auto clip = [&](double amps) {
      const double safe = std::isfinite(amps) ? std::clamp(amps, 0.0, limit) : 0.0;
      clipped = clipped || safe != amps;
      return safe;
    };
    command_.current_a_amp[j] = clip(command.current_a_amp(j));
    command_.current_b_amp[j] = clip(command.current_b_amp(j));
  }
  if (clipped) ++clipped_;
  return return_of(api_.write(handle_, &command_));
}

plant::ReturnType DriverHardware::lock(int joint) {
  if (joint < 0 || joint >= joint_count()) return plant::ReturnType::kError;
  return return_of(api_.lock(handle_, joint));
}

plant::ReturnType DriverHardware::unlock(int joint) {
  if (joint < 0 || joint >= joint_count()) return plant::ReturnType::kError;
  return return_of(api_.unlock(handle_, joint));
}

bool DriverHardware::is_locked(int joint) const {
  std::int32_t locked = 1;
  if (joint < 0 || joint >= joint_count()) return true;
  // A joint whose state the driver cannot tell is treated as braked: nothing assumes it free.
  return api_.is_locked(handle_, joint, &locked) != GRAVITAS_OK || locked != 0;
}

plant::MotionPermission DriverHardware::is_motion_permitted() {
  std::int32_t permitted = 0;
  std::array<char, 256> reason{};
  const gravitas_status status =
      api_.is_motion_permitted(handle_, &permitted, reason.data(), reason.size());
  reason.back() = '\0';
  if (status == GRAVITAS_NOT_SUPPORTED) return {};  // the device has no such sensor
  if (status != GRAVITAS_OK) {
    return {false, "the driver could not tell whether motion is permitted (status " +
                       std::to_string(status) + ")"};
  }
  return {permitted != 0, permitted != 0 ? std::string() : std::string(reason.data())};
}

calibration::ApplyStatus DriverHardware::apply_calibration(
    const estimator::CalibrationResult& result, std::uint64_t version) {
  gravitas_calibration c{};
  c.version = version;
  c.joint_count = joint_count();
  for (const auto& joint : result.joints) {
    if (joint.joint < 1 || joint.joint > c.joint_count) continue;
    c.gain_deg_per_v[joint.joint - 1] = joint.gain_deg_per_v;
    c.offset_deg[joint.joint - 1] = joint.offset_deg;
  }
  if (result.gravity_model.size() > GRAVITAS_DRIVER_MAX_GRAVITY_TERMS) {
    return calibration::ApplyStatus::kFailed;  // the ABI cannot carry it whole; never half a model
  }
  for (const auto& term : result.gravity_model) {
    gravitas_gravity_term& t = c.gravity_terms[c.gravity_term_count++];
    t.joint = term.joint - 1;
    for (int i = 0; i < 3; ++i) t.direction[i] = term.direction[static_cast<std::size_t>(i)];
    t.first_moment_kg_m = term.first_moment_kg_m;
  }
  const gravitas_status status = api_.apply_calibration(handle_, &c);
  if (status == GRAVITAS_OK) return calibration::ApplyStatus::kApplied;
  return status == GRAVITAS_NOT_SUPPORTED ? calibration::ApplyStatus::kNotSupported
                                          : calibration::ApplyStatus::kFailed;
}

}  // namespace gravitas::daemon::driver
