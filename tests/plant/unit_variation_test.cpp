// Unit-to-unit variation: a seed is a unit, every varied value stays inside its tolerance band and
// fills it, the datasheet stays nominal, and disabled tolerances give the nominal unit.
#include "plant/unit_variation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "plant/device_loader.hpp"

namespace gravitas::plant {
namespace {

TEST(UnitVariation, EmbeddedModelsVaryByDefault) {
  for (const std::string& name : embedded_device_names()) {
    EXPECT_TRUE(load_device(name).tolerances.enabled) << name;
  }
}

TEST(UnitVariation, DisabledToleranceGivesTheNominalUnit) {
  DeviceModel nominal = load_device("two-link");
  nominal.tolerances.enabled = false;
  const DeviceModel unit = manufacture_unit(nominal, 42);
  for (std::size_t j = 0; j < nominal.joints.size(); ++j) {
    EXPECT_EQ(unit.joints[j].sensor.gain_deg_per_v, nominal.joints[j].sensor.gain_deg_per_v);
    EXPECT_EQ(unit.joints[j].link.mass_kg, nominal.joints[j].link.mass_kg);
  }
}

TEST(UnitVariation, ASeedIsOneUnit) {
  const DeviceModel nominal = load_device("two-link");
  const DeviceModel a = manufacture_unit(nominal, 7), b = manufacture_unit(nominal, 7),
                    c = manufacture_unit(nominal, 8);
  EXPECT_EQ(a.joints[1].sensor.offset_deg, b.joints[1].sensor.offset_deg);
  EXPECT_EQ(a.joints[0].tendon.stiffness_n_per_m, b.joints[0].tendon.stiffness_n_per_m);
  EXPECT_NE(a.joints[1].sensor.offset_deg, c.joints[1].sensor.offset_deg);
  EXPECT_NE(a.joints[0].motor.torque_constant_n_m_per_a,
            c.joints[0].motor.torque_constant_n_m_per_a);
}

// Over 2,000 units every relative deviation lies in [-t, t] and reaches beyond 0.95 t on both
// sides: the band is the tolerance, no wider and no narrower.
TEST(UnitVariation, ValuesFillTheirToleranceBands) {
  const DeviceModel nominal = load_device("six-dof");
  const ManufacturingTolerances& t = nominal.tolerances;
  struct Band {
    double low = 1e9, high = -1e9;
    void add(double v) { low = std::min(low, v), high = std::max(high, v); }
  };
  Band gain, offset, mass, inertia, coulomb, motor_viscous, stiffness, kt;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const DeviceModel unit = manufacture_unit(nominal, seed);
    for (std::size_t j = 0; j < unit.joints.size(); ++j) {
      const JointTruth& u = unit.joints[j];
      const JointTruth& n = nominal.joints[j];
      gain.add(u.sensor.gain_deg_per_v / n.sensor.gain_deg_per_v - 1.0);
      offset.add(u.sensor.offset_deg - n.sensor.offset_deg);
      mass.add(u.link.mass_kg / n.link.mass_kg - 1.0);
      inertia.add(u.link.inertia_kg_m2(2, 2) / n.link.inertia_kg_m2(2, 2) -
                  u.link.mass_kg / n.link.mass_kg);
      coulomb.add(u.friction.coulomb_n_m / n.friction.coulomb_n_m - 1.0);
      motor_viscous.add(
          u.motor.viscous_friction_n_m_s_per_rad / n.motor.viscous_friction_n_m_s_per_rad - 1.0);
      stiffness.add(u.tendon.stiffness_n_per_m / n.tendon.stiffness_n_per_m - 1.0);
      kt.add(u.motor.torque_constant_n_m_per_a / n.motor.torque_constant_n_m_per_a - 1.0);
      EXPECT_EQ(u.link.com_m, n.link.com_m);
    }
    // The datasheet is what a prior may use: it never carries a unit's values.
    for (std::size_t j = 0; j < unit.description.joints.size(); ++j) {
      EXPECT_EQ(unit.description.joints[j].transmission.torque_constant_n_m_per_a,
                nominal.description.joints[j].transmission.torque_constant_n_m_per_a);
    }
  }
  const auto fills = [](const Band& b, double tol, const char* what) {
    EXPECT_GE(b.low, -tol * (1 + 1e-12)) << what;
    EXPECT_LE(b.high, tol * (1 + 1e-12)) << what;
    EXPECT_LT(b.low, -0.95 * tol) << what;
    EXPECT_GT(b.high, 0.95 * tol) << what;
  };
  fills(gain, t.sensor_gain_relative, "sensor gain");
  fills(offset, t.sensor_offset_deg, "sensor offset");
  fills(mass, t.mass_relative, "mass");
  fills(coulomb, t.friction_relative, "joint Coulomb friction");
  fills(motor_viscous, t.friction_relative, "motor viscous friction");
  fills(stiffness, t.tendon_stiffness_relative, "tendon stiffness");
  fills(kt, t.torque_constant_relative, "torque constant");
  EXPECT_LT(std::max(-inertia.low, inertia.high), 1e-12) << "inertia scales with the mass";
}

TEST(UnitVariation, LoaderRejectsBadTolerances) {
  std::string text(embedded_device_toml("two-link"));
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const auto message = [](const std::string& toml) {
    try {
      (void)parse_device(toml, "test.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(with("friction = 0.25", "friction = 0.5")).find("tolerances.friction"),
            std::string::npos);
  EXPECT_NE(message(with("friction = 0.25", "friction = -0.1")).find("[0, 0.5)"),
            std::string::npos);
  EXPECT_NE(message(with("enabled = true", "enabled = 1")).find("true or false"),
            std::string::npos);
  EXPECT_NE(message(with("mass = 0.03", "masses = 0.03")).find("not a known key"),
            std::string::npos);
  EXPECT_NE(message(with("sensor_offset_deg = 3.0", "sensor_offset_deg = 90.0"))
                .find("sensor_offset_deg"),
            std::string::npos);
}

}  // namespace
}  // namespace gravitas::plant
