#include "plant/driver/driver_abi.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace gravitas::plant::driver_abi {

namespace {

void copy_name(const std::string& name, char (&field)[GRAVITAS_DRIVER_NAME_SIZE]) {
  const std::size_t n = std::min(name.size(), sizeof field - 1);
  std::memcpy(field, name.data(), n);
  field[n] = '\0';
}

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument("driver description: " + where + " " + what);
}

double finite(double v, const std::string& where) {
  if (!std::isfinite(v)) bad(where, "must be a finite number");
  return v;
}

double positive(double v, const std::string& where) {
  if (!(finite(v, where) > 0.0)) bad(where, "must be positive");
  return v;
}

double non_negative(double v, const std::string& where) {
  if (!(finite(v, where) >= 0.0)) bad(where, "must not be negative");
  return v;
}

std::string name_of(const char (&field)[GRAVITAS_DRIVER_NAME_SIZE], const std::string& where) {
  if (std::memchr(field, '\0', sizeof field) == nullptr) bad(where, "is not NUL-terminated");
  std::string name = text_of(field, sizeof field);
  if (name.empty()) bad(where, "must not be empty");
  return name;
}

JointDescription joint_from_abi(const gravitas_joint_description& j, const std::string& at) {
  JointDescription jd;
  jd.name = name_of(j.name, at + ".name");
  for (int i = 0; i < 3; ++i) {
    jd.placement.origin_m(i) = finite(j.origin_m[i], at + ".origin_m");
    jd.com_direction(i) = finite(j.com_direction[i], at + ".com_direction");
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      jd.placement.rotation(r, c) = finite(j.rotation[3 * r + c], at + ".rotation");
    }
  }
  const Eigen::Matrix3d& rot = jd.placement.rotation;
  if (!(rot.transpose() * rot).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      std::abs(rot.determinant() - 1.0) > 1e-6) {
    bad(at + ".rotation", "is not a rotation (orthonormal, determinant 1)");
  }
  if (std::abs(jd.com_direction.norm() - 1.0) > 1e-6) {
    bad(at + ".com_direction", "must be a unit vector");
  }
  jd.limit_min_v = finite(j.limit_min_v, at + ".limit_min_v");
  jd.limit_max_v = finite(j.limit_max_v, at + ".limit_max_v");
  jd.adc_min_v = finite(j.adc_min_v, at + ".adc_min_v");
  jd.adc_max_v = finite(j.adc_max_v, at + ".adc_max_v");
  if (!(jd.limit_min_v < jd.limit_max_v)) bad(at + ".limit_min_v", "must be below limit_max_v");
  if (!(jd.adc_min_v < jd.adc_max_v)) bad(at + ".adc_min_v", "must be below adc_max_v");
  if (jd.limit_min_v < jd.adc_min_v || jd.limit_max_v > jd.adc_max_v) {
    bad(at + ".limit_min_v", "joint limits must lie inside the ADC span");
  }
  jd.differentiator_gain_s = positive(j.differentiator_gain_s, at + ".differentiator_gain_s");
  jd.velocity_limit_v_per_s =
      non_negative(j.velocity_limit_v_per_s, at + ".velocity_limit_v_per_s");
  TransmissionDatasheet& t = jd.transmission;
  t.joint_drum_radius_m = positive(j.joint_drum_radius_m, at + ".joint_drum_radius_m");
  t.motor_capstan_radius_m = positive(j.motor_capstan_radius_m, at + ".motor_capstan_radius_m");
  t.torque_constant_n_m_per_a =
      positive(j.torque_constant_n_m_per_a, at + ".torque_constant_n_m_per_a");
  t.current_limit_a = positive(j.current_limit_a, at + ".current_limit_a");
  t.pretension_n = non_negative(j.pretension_n, at + ".pretension_n");
  return jd;
}

}  // namespace

std::string text_of(const char* field, std::size_t size) {
  const void* end = std::memchr(field, '\0', size);
  return {field,
          end == nullptr ? size : static_cast<std::size_t>(static_cast<const char*>(end) - field)};
}

gravitas_device_description to_abi(const DeviceDescription& description) {
  gravitas_device_description out{};
  copy_name(description.name, out.name);
  out.period_s = description.period_s;
  for (int i = 0; i < 3; ++i) out.gravity_m_per_s2[i] = description.gravity_m_per_s2(i);
  out.joint_count = description.joint_count();
  for (int k = 0; k < description.joint_count() && k < kMaxJoints; ++k) {
    const JointDescription& jd = description.joints[static_cast<std::size_t>(k)];
    gravitas_joint_description& j = out.joints[k];
    copy_name(jd.name, j.name);
    for (int i = 0; i < 3; ++i) {
      j.origin_m[i] = jd.placement.origin_m(i);
      j.com_direction[i] = jd.com_direction(i);
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) j.rotation[3 * r + c] = jd.placement.rotation(r, c);
    }
    j.limit_min_v = jd.limit_min_v;
    j.limit_max_v = jd.limit_max_v;
    j.adc_min_v = jd.adc_min_v;
    j.adc_max_v = jd.adc_max_v;
    j.differentiator_gain_s = jd.differentiator_gain_s;
    j.velocity_limit_v_per_s = jd.velocity_limit_v_per_s;
    j.joint_drum_radius_m = jd.transmission.joint_drum_radius_m;
    j.motor_capstan_radius_m = jd.transmission.motor_capstan_radius_m;
    j.torque_constant_n_m_per_a = jd.transmission.torque_constant_n_m_per_a;
    j.current_limit_a = jd.transmission.current_limit_a;
    j.pretension_n = jd.transmission.pretension_n;
  }
  return out;
}

DeviceDescription from_abi(const gravitas_device_description& d) {
  DeviceDescription out;
  out.name = name_of(d.name, "name");
  out.period_s = positive(d.period_s, "period_s");
  // The estimator's loops are sized by the period: a 1 kHz device is 1e-3 s; outside 1e-4..0.1 s
  // the procedure's durations in samples are unreasonable.
  if (out.period_s < 1e-4 || out.period_s > 0.1) bad("period_s", "must be within 1e-4..0.1 s");
  for (int i = 0; i < 3; ++i) out.gravity_m_per_s2(i) = finite(d.gravity_m_per_s2[i], "gravity");
  if (out.gravity_m_per_s2.norm() < 1.0) {
    bad("gravity_m_per_s2", "must be the gravity vector (|g| about 9.81 m/s^2)");
  }
  if (d.joint_count < 1 || d.joint_count > GRAVITAS_DRIVER_MAX_JOINTS) {
    bad("joint_count", "must be 1.." + std::to_string(GRAVITAS_DRIVER_MAX_JOINTS) + ", not " +
                           std::to_string(d.joint_count));
  }
  for (int k = 0; k < d.joint_count; ++k) {
    out.joints.push_back(joint_from_abi(d.joints[k], "joints[" + std::to_string(k) + "]"));
  }
  return out;
}

void to_abi(const SensorReading& reading, int joints, gravitas_sensor_reading& out) {
  out.time_s = reading.time_s;
  for (int j = 0; j < joints; ++j) {
    const auto u = static_cast<std::size_t>(j);
    out.position_v[j] = reading.position_v(j);
    out.velocity_v_per_s[j] = reading.velocity_v_per_s(j);
    out.position_status[j] = static_cast<std::uint8_t>(reading.position_status[u]);
    out.velocity_status[j] = static_cast<std::uint8_t>(reading.velocity_status[u]);
  }
}

namespace {

ChannelStatus channel_of(std::uint8_t status) {
  switch (status) {
    case GRAVITAS_CHANNEL_OK:
      return ChannelStatus::kOk;
    case GRAVITAS_CHANNEL_SATURATED:
      return ChannelStatus::kSaturated;
    default:
      return ChannelStatus::kInvalid;  // anything else cannot be trusted
  }
}

}  // namespace

void from_abi(const gravitas_sensor_reading& reading, int joints, SensorReading& out) {
  out.time_s = reading.time_s;
  out.position_v.resize(joints);
  out.velocity_v_per_s.resize(joints);
  for (int j = 0; j < joints; ++j) {
    const auto u = static_cast<std::size_t>(j);
    out.position_v(j) = reading.position_v[j];
    out.velocity_v_per_s(j) = reading.velocity_v_per_s[j];
    out.position_status[u] = channel_of(reading.position_status[j]);
    out.velocity_status[u] = channel_of(reading.velocity_status[j]);
  }
}

void to_abi(const MotorCommand& command, int joints, gravitas_motor_command& out) {
  for (int j = 0; j < joints; ++j) {
    out.current_a_amp[j] = command.current_a_amp(j);
    out.current_b_amp[j] = command.current_b_amp(j);
  }
}

void from_abi(const gravitas_motor_command& command, int joints, MotorCommand& out) {
  out.current_a_amp.resize(joints);
  out.current_b_amp.resize(joints);
  for (int j = 0; j < joints; ++j) {
    out.current_a_amp(j) = command.current_a_amp[j];
    out.current_b_amp(j) = command.current_b_amp[j];
  }
}

}  // namespace gravitas::plant::driver_abi
