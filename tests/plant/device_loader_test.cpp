// Device files: the embedded models load, and bad files are refused with a precise message.
#include "plant/device_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace gravitas::plant {
namespace {

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  return text;
}

std::string error_of(const std::string& toml) {
  try {
    (void)parse_device(toml, "bad.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DeviceLoader, EmbeddedModelsCarryThePapersCalibration) {
  EXPECT_EQ(embedded_device_names(), (std::vector<std::string>{"two-link", "six-dof"}));
  const DeviceModel two = load_device("two-link");
  ASSERT_EQ(two.description.joint_count(), 2);
  EXPECT_DOUBLE_EQ(two.joints[0].sensor.gain_deg_per_v, -7.638);
  EXPECT_DOUBLE_EQ(two.joints[0].sensor.offset_deg, -17.544);
  EXPECT_DOUBLE_EQ(two.joints[1].sensor.gain_deg_per_v, -9.052);
  EXPECT_DOUBLE_EQ(two.joints[1].sensor.offset_deg, 26.299);
  EXPECT_EQ(load_device("six-dof").description.joint_count(), 6);
}

TEST(DeviceLoader, LoadsAFileByPath) {
  const std::string path = ::testing::TempDir() + "/custom-device.toml";
  std::ofstream(path) << replace(std::string(embedded_device_toml("two-link")),
                                 "name = \"two-link\"", "name = \"custom\"");
  EXPECT_EQ(load_device(path).description.name, "custom");
  EXPECT_THROW((void)load_device("/nonexistent/device.toml"), std::invalid_argument);
}

TEST(DeviceLoader, ErrorsNameTheFileTheKeyAndTheProblem) {
  const std::string good(embedded_device_toml("two-link"));
  std::string e = error_of(replace(good, "mass_kg = 0.25", "mass_kg = -0.25"));
  EXPECT_NE(e.find("bad.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("link.mass_kg"), std::string::npos) << e;
  EXPECT_NE(e.find(">= 0"), std::string::npos) << e;

  e = error_of(replace(good, "mass_kg = 0.25", "mass_kgg = 0.25"));
  EXPECT_NE(e.find("joint[1].link.mass_kgg"), std::string::npos) << e;
  EXPECT_NE(e.find("not a known key"), std::string::npos) << e;

  e = error_of(replace(good, "gain_deg_per_v = -7.638", "gain_deg_per_v = \"steep\""));
  EXPECT_NE(e.find("joint[1].sensor.gain_deg_per_v"), std::string::npos) << e;

  e = error_of(replace(good, "period_s = 0.001", "period_s = [1"));
  EXPECT_NE(e.find("bad.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid TOML"), std::string::npos) << e;

  e = error_of(replace(good, "limit_min_v = -7.5", "limit_min_v = 7.9"));
  EXPECT_NE(e.find("limit_min_v"), std::string::npos) << e;

  e = error_of(replace(good, "  inertia_kg_m2 = [2.0e-5, 8.5e-4, 8.5e-4, 0.0, 0.0, 0.0]",
                       "  inertia_kg_m2 = [2.0e-5, 8.5e-4, 1.0e-2, 0.0, 0.0, 0.0]"));
  EXPECT_NE(e.find("not physical"), std::string::npos) << e;

  e = error_of(replace(good, "[[joint]]\nname = \"shoulder\"", "[[joint]]\nnom = \"shoulder\""));
  EXPECT_NE(e.find("'joint[1].nom'"), std::string::npos) << e;

  e = error_of(replace(good, "integrator = \"rk4-low-dissipation\"", "integrator = \"euler\""));
  EXPECT_NE(e.find("'integrator'"), std::string::npos) << e;
  EXPECT_NE(e.find("rk4-low-dissipation"), std::string::npos) << e;
  EXPECT_NE(e.find("\"euler\""), std::string::npos) << e;

  e = error_of(replace(good, "integrator = \"rk4-low-dissipation\"\n", ""));
  EXPECT_NE(e.find("'integrator' is missing"), std::string::npos) << e;
}

TEST(DeviceLoader, IntegratorKeySelectsTheMethod) {
  EXPECT_EQ(load_device("two-link").integrator, Integrator::kLowDissipationRk4);
  const std::string path = ::testing::TempDir() + "classic.toml";
  std::ofstream(path) << replace(std::string(embedded_device_toml("two-link")),
                                 "integrator = \"rk4-low-dissipation\"",
                                 "integrator = \"rk4-classic\"");
  EXPECT_EQ(load_device(path).integrator, Integrator::kClassicRk4);
}

}  // namespace
}  // namespace gravitas::plant
