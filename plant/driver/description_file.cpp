#include "plant/driver/description_file.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "plant/bounded_file.hpp"
#include "plant/device_loader.hpp"
#include "plant/device_model.hpp"
#include "plant/driver/driver_abi.hpp"
#include "plant/toml_reader.hpp"

namespace gravitas::plant::driver_abi {

namespace {

using toml_reader::TableReader;

JointDescription read_joint(const TableReader& jr) {
  jr.allow_only({"name", "origin_m", "rpy_deg", "com_direction", "limit_min_v", "limit_max_v",
                 "adc_min_v", "adc_max_v", "differentiator_gain_s", "velocity_limit_v_per_s",
                 "transmission"});
  JointDescription jd;
  toml_reader::read_joint_frame(jr, jd);
  const Eigen::Vector3d com = jr.vector3("com_direction");
  if (!(com.norm() > 0.0)) jr.fail("com_direction", "must not be [0, 0, 0]");
  jd.com_direction = com.normalized();
  jd.adc_min_v = jr.number("adc_min_v");
  jd.adc_max_v = jr.number("adc_max_v");
  jd.differentiator_gain_s = jr.number("differentiator_gain_s");
  const TableReader t = jr.sub("transmission");
  t.allow_only({"joint_drum_radius_m", "motor_capstan_radius_m", "torque_constant_n_m_per_a",
                "current_limit_a", "pretension_n"});
  jd.transmission.joint_drum_radius_m = t.number("joint_drum_radius_m");
  jd.transmission.motor_capstan_radius_m = t.number("motor_capstan_radius_m");
  jd.transmission.torque_constant_n_m_per_a = t.number("torque_constant_n_m_per_a");
  jd.transmission.current_limit_a = t.number("current_limit_a");
  jd.transmission.pretension_n = t.number("pretension_n");
  return jd;
}

}  // namespace

DeviceDescription load_description_file(const std::string& path) {
  const std::string text = read_bounded_file(
      path, "device description",
      "a driver's description is a TOML file (docs/DRIVERS.md, \"A description file\")");
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << path << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw std::invalid_argument(msg.str());
  }
  // A whole model names its integrator; a description has no simulation to integrate.
  if (root.contains("integrator")) return parse_device(text, path).description;

  const TableReader top(root, path, "");
  top.allow_only({"name", "period_s", "gravity_m_per_s2", "joint"});
  DeviceDescription d;
  d.name = top.text("name");
  d.period_s = top.number("period_s");
  d.gravity_m_per_s2 = top.vector3("gravity_m_per_s2");
  const toml::array* joints = root["joint"].as_array();
  if (joints == nullptr || joints->empty()) top.fail("joint", "must be a non-empty [[joint]] list");
  if (joints->size() > static_cast<std::size_t>(kMaxJoints)) {
    top.fail("joint", "lists " + std::to_string(joints->size()) + " joints; at most " +
                          std::to_string(kMaxJoints) + " are supported");
  }
  for (std::size_t j = 0; j < joints->size(); ++j) {
    const toml::table* jt = (*joints)[j].as_table();
    if (jt == nullptr) top.fail("joint", "entries must be tables ([[joint]])");
    d.joints.push_back(read_joint(TableReader(*jt, path, "joint[" + std::to_string(j + 1) + "].")));
  }
  // The checks a driver's own description passes (ranges, limits inside the ADC span, period),
  // joint by joint so that an error names the file's joint.
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    DeviceDescription one = d;
    one.joints = {d.joints[j]};
    try {
      (void)from_abi(to_abi(one));
    } catch (const std::invalid_argument& e) {
      std::string what = e.what();
      const std::string abi_name = "joints[0]";
      if (const auto at = what.find(abi_name); at != std::string::npos) {
        what.replace(at, abi_name.size(), "joint[" + std::to_string(j + 1) + "]");
      }
      throw std::invalid_argument(path + ": " + what);
    }
  }
  return d;
}

}  // namespace gravitas::plant::driver_abi
