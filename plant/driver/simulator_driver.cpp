// The simulated hand-controller as a driver plugin (libgravitas-simulator.so): the reference
// implementation of gravitas/driver.h. gravitasd drives it exactly as it drives a real device's
// driver, so the seam is proven by the code path a real driver takes. Configured by
// driver_config (simulator_driver_config.hpp). No C++ exception crosses the C boundary.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <optional>
#include <string>

#include "gravitas/driver.h"
#include "plant/device_loader.hpp"
#include "plant/driver/driver_abi.hpp"
#include "plant/driver/simulator_driver_config.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"

struct gravitas_driver {
  gravitas::plant::simulator_driver::Config config;
  gravitas::plant::SimulatedHand hand;
  gravitas::plant::SensorReading reading;
  gravitas::plant::MotorCommand command;
};

namespace {

using gravitas::plant::ReturnType;
namespace abi = gravitas::plant::driver_abi;

void put(const std::string& text, char* out, size_t size) {
  if (out == nullptr || size == 0) return;
  std::snprintf(out, size, "%s", text.c_str());
}

gravitas_status status_of(ReturnType r) {
  return r == ReturnType::kOk ? GRAVITAS_OK : GRAVITAS_INVALID_ARGUMENT;
}

bool joint_ok(const gravitas_driver* d, int32_t joint) {
  return d != nullptr && joint >= 0 && joint < d->hand.joint_count();
}

double device_time_s(const gravitas_driver* d) { return d->hand.state().time_s; }

// Taken over by its operator now (take_over_after_s .. + take_over_for_s of device time).
bool taken_over(const gravitas_driver* d) {
  const double t = device_time_s(d);
  return t >= d->config.take_over_after_s &&
         t - d->config.take_over_after_s < d->config.take_over_for_s;
}

gravitas_status sim_open(const char* config, gravitas_driver** handle, char* error,
                         size_t error_size) {
  if (config == nullptr || handle == nullptr) {
    put("open: config and handle must not be NULL", error, error_size);
    return GRAVITAS_INVALID_ARGUMENT;
  }
  try {
    auto parsed = gravitas::plant::simulator_driver::parse_config(config);
    gravitas::plant::DeviceModel model = gravitas::plant::load_device(parsed.model);
    if (parsed.unit_variation) {
      model = gravitas::plant::manufacture_unit(std::move(model), parsed.seed);
    }
    gravitas::plant::SimulatedHand hand(std::move(model), parsed.seed);
    *handle = new gravitas_driver{std::move(parsed), std::move(hand), {}, {}};
    return GRAVITAS_OK;
  } catch (const std::invalid_argument& e) {
    put(e.what(), error, error_size);
    return GRAVITAS_INVALID_ARGUMENT;
  } catch (const std::exception& e) {
    put(e.what(), error, error_size);
    return GRAVITAS_ERROR;
  }
}

gravitas_status sim_describe(gravitas_driver* d, gravitas_device_description* out) {
  if (d == nullptr || out == nullptr) return GRAVITAS_INVALID_ARGUMENT;
  if (!d->config.describe) return GRAVITAS_NOT_SUPPORTED;
  *out = abi::to_abi(d->hand.description());
  return GRAVITAS_OK;
}

gravitas_status sim_read(gravitas_driver* d, gravitas_sensor_reading* out) {
  if (d == nullptr || out == nullptr) return GRAVITAS_INVALID_ARGUMENT;
  const ReturnType r = d->hand.read(d->reading);
  if (r != ReturnType::kOk) return GRAVITAS_ERROR;
  abi::to_abi(d->reading, d->hand.joint_count(), *out);
  return GRAVITAS_OK;
}

gravitas_status sim_write(gravitas_driver* d, const gravitas_motor_command* command) {
  if (d == nullptr || command == nullptr) return GRAVITAS_INVALID_ARGUMENT;
  if (taken_over(d)) return GRAVITAS_NOT_PERMITTED;
  abi::from_abi(*command, d->hand.joint_count(), d->command);
  return d->hand.write(d->command) == ReturnType::kOk ? GRAVITAS_OK : GRAVITAS_ERROR;
}

gravitas_status sim_lock(gravitas_driver* d, int32_t joint) {
  if (!joint_ok(d, joint)) return GRAVITAS_INVALID_ARGUMENT;
  return status_of(d->hand.lock(joint));
}

gravitas_status sim_unlock(gravitas_driver* d, int32_t joint) {
  if (!joint_ok(d, joint)) return GRAVITAS_INVALID_ARGUMENT;
  return status_of(d->hand.unlock(joint));
}

gravitas_status sim_is_locked(gravitas_driver* d, int32_t joint, int32_t* locked) {
  if (!joint_ok(d, joint) || locked == nullptr) return GRAVITAS_INVALID_ARGUMENT;
  *locked = d->hand.is_locked(joint) ? 1 : 0;
  return GRAVITAS_OK;
}

gravitas_status sim_is_motion_permitted(gravitas_driver* d, int32_t* permitted, char* reason,
                                        size_t reason_size) {
  if (d == nullptr || permitted == nullptr) return GRAVITAS_INVALID_ARGUMENT;
  *permitted = 0;
  if (!d->config.refuse_motion.empty()) {
    put(d->config.refuse_motion, reason, reason_size);
  } else if (taken_over(d)) {
    put("the device is taken over by its operator", reason, reason_size);
  } else {
    *permitted = 1;
    put("", reason, reason_size);
  }
  return GRAVITAS_OK;
}

gravitas_status sim_apply_calibration(gravitas_driver* d, const gravitas_calibration* c) {
  if (d == nullptr || c == nullptr || c->joint_count != d->hand.joint_count()) {
    return GRAVITAS_INVALID_ARGUMENT;
  }
  if (d->config.applied_file.empty()) return GRAVITAS_OK;  // nothing to keep it in
  // What a device would put in its EEPROM; written whole, then renamed, so a reader never
  // sees half of it.
  const std::string temporary = d->config.applied_file + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out.precision(17);
    out << "version " << c->version << "\n";
    for (int j = 0; j < c->joint_count; ++j) {
      out << "joint " << j + 1 << " gain_deg_per_v " << c->gain_deg_per_v[j] << " offset_deg "
          << c->offset_deg[j] << "\n";
    }
    out << "gravity_terms " << c->gravity_term_count << "\n";
    if (!out.flush()) return GRAVITAS_ERROR;
  }
  return std::rename(temporary.c_str(), d->config.applied_file.c_str()) == 0 ? GRAVITAS_OK
                                                                             : GRAVITAS_ERROR;
}

void sim_close(gravitas_driver* d) {
  if (d == nullptr) return;
  for (int j = 0; j < d->hand.joint_count(); ++j) (void)d->hand.lock(j);  // braked at rest
  delete d;
}

constexpr gravitas_driver_api kApi{
    GRAVITAS_DRIVER_ABI_VERSION,
    "gravitas-simulator",
    sim_open,
    sim_describe,
    sim_read,
    sim_write,
    sim_lock,
    sim_unlock,
    sim_is_locked,
    sim_is_motion_permitted,
    sim_apply_calibration,
    sim_close,
};

}  // namespace

extern "C" __attribute__((visibility("default"))) const gravitas_driver_api* gravitas_driver_entry(
    void) {
  return &kApi;
}
