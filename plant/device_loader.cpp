#include "plant/device_loader.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "plant/bounded_file.hpp"
#include "plant/embedded_devices.hpp"  // generated
#include "plant/toml_reader.hpp"

namespace gravitas::plant {
namespace {

using toml_reader::TableReader;

void read_joint(const TableReader& jr, JointDescription& jd, JointTruth& jt) {
  jr.allow_only({"name", "origin_m", "rpy_deg", "limit_min_v", "limit_max_v",
                 "velocity_limit_v_per_s", "link", "sensor", "tendon", "motor", "friction",
                 "end_stop"});
  toml_reader::read_joint_frame(jr, jd);

  const TableReader link = jr.sub("link");
  link.allow_only({"mass_kg", "com_m", "inertia_kg_m2"});
  jt.link.mass_kg = link.number("mass_kg");
  jt.link.com_m = link.vector3("com_m");
  const auto in = link.numbers<6>("inertia_kg_m2");
  jt.link.inertia_kg_m2 << in[0], in[3], in[4], in[3], in[1], in[5], in[4], in[5], in[2];
  const double com_norm = jt.link.com_m.norm();
  jd.com_direction =
      com_norm > 0.0 ? Eigen::Vector3d(jt.link.com_m / com_norm) : Eigen::Vector3d::Zero();

  const TableReader sensor = jr.sub("sensor");
  sensor.allow_only({"gain_deg_per_v", "offset_deg", "position_noise_v",
                     "differentiator_bandwidth_hz", "differentiator_gain_s", "velocity_noise_v",
                     "adc_bits", "adc_min_v", "adc_max_v"});
  jt.sensor.gain_deg_per_v = sensor.number("gain_deg_per_v");
  jt.sensor.offset_deg = sensor.number("offset_deg");
  jt.sensor.position_noise_v = sensor.number("position_noise_v");
  jt.sensor.differentiator_bandwidth_hz = sensor.number("differentiator_bandwidth_hz");
  jd.differentiator_gain_s = sensor.number("differentiator_gain_s");
  jt.sensor.velocity_noise_v = sensor.number("velocity_noise_v");
  jt.sensor.adc_bits = sensor.integer("adc_bits");
  jd.adc_min_v = sensor.number("adc_min_v");
  jd.adc_max_v = sensor.number("adc_max_v");

  const TableReader tendon = jr.sub("tendon");
  tendon.allow_only({"stiffness_n_per_m", "damping_n_s_per_m", "pretension_n",
                     "joint_drum_radius_m", "motor_capstan_radius_m"});
  jt.tendon.stiffness_n_per_m = tendon.number("stiffness_n_per_m");
  jt.tendon.damping_n_s_per_m = tendon.number("damping_n_s_per_m");
  jd.transmission.pretension_n = tendon.number("pretension_n");
  jd.transmission.joint_drum_radius_m = tendon.number("joint_drum_radius_m");
  jd.transmission.motor_capstan_radius_m = tendon.number("motor_capstan_radius_m");

  const TableReader motor = jr.sub("motor");
  motor.allow_only({"rotor_inertia_kg_m2", "torque_constant_n_m_per_a", "current_limit_a",
                    "coulomb_friction_n_m", "viscous_friction_n_m_s_per_rad",
                    "coulomb_velocity_scale_rad_per_s"});
  jt.motor.rotor_inertia_kg_m2 = motor.number("rotor_inertia_kg_m2");
  jt.motor.torque_constant_n_m_per_a = motor.number("torque_constant_n_m_per_a");
  jt.motor.current_limit_a = motor.number("current_limit_a");
  jt.motor.coulomb_friction_n_m = motor.number("coulomb_friction_n_m");
  jt.motor.viscous_friction_n_m_s_per_rad = motor.number("viscous_friction_n_m_s_per_rad");
  jt.motor.coulomb_velocity_scale_rad_per_s = motor.number("coulomb_velocity_scale_rad_per_s");
  jd.transmission.torque_constant_n_m_per_a = jt.motor.torque_constant_n_m_per_a;
  jd.transmission.current_limit_a = jt.motor.current_limit_a;

  const TableReader friction = jr.sub("friction");
  friction.allow_only({"coulomb_n_m", "viscous_n_m_s_per_rad", "coulomb_velocity_scale_rad_per_s"});
  jt.friction.coulomb_n_m = friction.number("coulomb_n_m");
  jt.friction.viscous_n_m_s_per_rad = friction.number("viscous_n_m_s_per_rad");
  jt.friction.coulomb_velocity_scale_rad_per_s =
      friction.number("coulomb_velocity_scale_rad_per_s");

  const TableReader stop = jr.sub("end_stop");
  stop.allow_only({"stiffness_n_m_per_rad", "damping_n_m_s_per_rad"});
  jt.end_stop.stiffness_n_m_per_rad = stop.number("stiffness_n_m_per_rad");
  jt.end_stop.damping_n_m_s_per_rad = stop.number("damping_n_m_s_per_rad");
}

void read_tolerances(const TableReader& tr, ManufacturingTolerances& t) {
  tr.allow_only({"enabled", "sensor_gain", "sensor_offset_deg", "mass", "friction",
                 "tendon_stiffness", "torque_constant"});
  t.enabled = tr.boolean("enabled");
  // A relative tolerance of 0.5 or more would let a part lose half its value: not a tolerance.
  const auto relative = [&](std::string_view key) {
    const double v = tr.number(key);
    if (v < 0.0 || v >= 0.5) tr.fail(key, "must be a fraction in [0, 0.5)");
    return v;
  };
  t.sensor_gain_relative = relative("sensor_gain");
  t.sensor_offset_deg = tr.number("sensor_offset_deg");
  if (t.sensor_offset_deg < 0.0 || t.sensor_offset_deg > 45.0) {
    tr.fail("sensor_offset_deg", "must be in [0, 45] degrees");
  }
  t.mass_relative = relative("mass");
  t.friction_relative = relative("friction");
  t.tendon_stiffness_relative = relative("tendon_stiffness");
  t.torque_constant_relative = relative("torque_constant");
}

}  // namespace

std::vector<std::string> embedded_device_names() {
  std::vector<std::string> names;
  for (const auto& device : kEmbeddedDevices) names.emplace_back(device.name);
  return names;
}

std::string_view embedded_device_toml(std::string_view name) {
  for (const auto& device : kEmbeddedDevices) {
    if (device.name == name) return device.toml;
  }
  throw std::invalid_argument("unknown embedded device '" + std::string(name) +
                              "' (known: two-link, six-dof)");
}

DeviceModel parse_device(std::string_view toml_text, std::string_view source) {
  const std::string src(source);
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << src << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw std::invalid_argument(msg.str());
  }
  const TableReader top(root, src, "");
  top.allow_only(
      {"name", "period_s", "integrator", "substeps", "gravity_m_per_s2", "tolerances", "joint"});
  DeviceModel model;
  model.source = src;
  model.description.name = top.text("name");
  model.description.period_s = top.number("period_s");
  const std::string integrator = top.text("integrator");
  const std::optional<Integrator> method = integrator_from_string(integrator);
  if (!method) {
    top.fail("integrator", "must be \"" + std::string(to_string(Integrator::kLowDissipationRk4)) +
                               "\" or \"" + std::string(to_string(Integrator::kClassicRk4)) +
                               "\", not \"" + integrator + "\"");
  }
  model.integrator = *method;
  model.substeps = top.integer("substeps");
  model.description.gravity_m_per_s2 = top.vector3("gravity_m_per_s2");
  if (root.contains("tolerances")) read_tolerances(top.sub("tolerances"), model.tolerances);
  const toml::array* joints = root["joint"].as_array();
  if (joints == nullptr || joints->empty()) top.fail("joint", "must be a non-empty [[joint]] list");
  for (std::size_t j = 0; j < joints->size(); ++j) {
    const toml::table* jt = (*joints)[j].as_table();
    if (jt == nullptr) top.fail("joint", "entries must be tables ([[joint]])");
    const TableReader reader(*jt, src, "joint[" + std::to_string(j + 1) + "].");
    JointDescription description;
    JointTruth truth;
    read_joint(reader, description, truth);
    model.description.joints.push_back(std::move(description));
    model.joints.push_back(truth);
  }
  validate(model);
  return model;
}

DeviceModel load_device(std::string_view name_or_path) {
  for (const auto& device : kEmbeddedDevices) {
    if (device.name == name_or_path) {
      return parse_device(device.toml, "embedded:" + std::string(device.name));
    }
  }
  const std::string path(name_or_path);
  const std::string text = plant::read_bounded_file(
      path, "device file", "a device is an embedded model, two-link or six-dof, or a TOML file");
  return parse_device(text, path);
}

}  // namespace gravitas::plant
