// Device files: the embedded models load, and bad files are refused with a precise message.
#include "plant/device_loader.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "plant/bounded_file.hpp"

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
  EXPECT_NE(e.find("positive"), std::string::npos) << e;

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

// Values that passed validation and then made the first cycle throw, run out of memory or end
// in vector::reserve: each is refused at load, naming the key, the value and the range.
TEST(DeviceLoader, RefusesValuesOutsideTheCalibratableRange) {
  const std::string good(embedded_device_toml("two-link"));
  struct Case {
    std::string from, to, key, value, range;
  };
  const std::vector<Case> cases{
      {"period_s = 0.001", "period_s = 1e-6", "'period_s'", "1e-06", "[0.0001, 0.002]"},
      {"period_s = 0.001", "period_s = 1e-300", "'period_s'", "1e-300", "[0.0001, 0.002]"},
      {"period_s = 0.001", "period_s = 0.1", "'period_s'", "0.1", "[0.0001, 0.002]"},
      {"period_s = 0.001", "period_s = 0.0", "'period_s'", "is 0 s", "[0.0001, 0.002]"},
      {"substeps = 1", "substeps = 101", "'substeps'", "101", "[1, 100]"},
      {"gravity_m_per_s2 = [0.0, -9.81, 0.0]", "gravity_m_per_s2 = [0.0, 0.0, 0.0]",
       "'gravity_m_per_s2'", "magnitude 0", "[1, 50]"},
      {"gravity_m_per_s2 = [0.0, -9.81, 0.0]", "gravity_m_per_s2 = [0.0, -1e6, 0.0]",
       "'gravity_m_per_s2'", "1e+06", "[1, 50]"},
      {"com_m = [0.09, 0.0, 0.0]", "com_m = [0.0, 0.0, 0.0]", "'link.com_m'", "lies 0 m",
       "1e-06 to 10 m off it"},
      {"com_m = [0.09, 0.0, 0.0]", "com_m = [1e300, 0.0, 0.0]", "'link.com_m'", "lies 1e+300 m",
       "1e-06 to 10 m off it"},
      {"mass_kg = 0.25", "mass_kg = 0.0", "'link.mass_kg'", "positive", "positive"},
      {"gain_deg_per_v = -7.638", "gain_deg_per_v = -1e-300", "'sensor.gain_deg_per_v'", "-1e-300",
       "[0.01, 1000]"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(replace(good, c.from, c.to));
    EXPECT_NE(e.find("bad.toml"), std::string::npos) << c.to << ": " << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << c.to << ": " << e;
    EXPECT_NE(e.find(c.value), std::string::npos) << c.to << ": " << e;
    EXPECT_NE(e.find(c.range), std::string::npos) << c.to << ": " << e;
  }
  // The range's ends are accepted.
  EXPECT_NO_THROW((void)parse_device(replace(good, "period_s = 0.001", "period_s = 0.002"), "b"));
  EXPECT_NO_THROW((void)parse_device(replace(good, "period_s = 0.001", "period_s = 0.0001"), "b"));
}

std::string load_error(const std::string& path) {
  try {
    (void)load_device(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// /dev/zero was read until the kernel killed the process: a device file is a regular file of at
// most 1 MiB, and the message names the file.
TEST(DeviceLoader, RefusesNonRegularAndOversizedFiles) {
  std::string e = load_error("/dev/zero");
  EXPECT_NE(e.find("'/dev/zero'"), std::string::npos) << e;
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;

  e = load_error(::testing::TempDir());
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;

  const std::string fifo = ::testing::TempDir() + "/device-fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  e = load_error(fifo);  // no writer: must neither hang nor read
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  ::unlink(fifo.c_str());

  const std::string big = ::testing::TempDir() + "/big-device.toml";
  {
    std::ofstream out(big);
    out << embedded_device_toml("two-link");
    out << std::string(plant::kMaxInputFileBytes, '#');
  }
  e = load_error(big);
  EXPECT_NE(e.find(big), std::string::npos) << e;
  EXPECT_NE(e.find("larger than the limit of 1 MiB"), std::string::npos) << e;

  e = load_error("/nonexistent/device.toml");
  EXPECT_NE(e.find("/nonexistent/device.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("embedded model"), std::string::npos) << e;
}

}  // namespace
}  // namespace gravitas::plant
