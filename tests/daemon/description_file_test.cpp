// A driver's device described by a file beside it: the shipped example describes two-link as its
// model does, a whole model file is accepted for its description, a bad file is refused naming
// the file and the key, and a driver that does not describe its device is opened with the file.
#include "plant/driver/description_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon/driver/driver_hardware.hpp"
#include "daemon/driver/driver_library.hpp"
#include "plant/device_loader.hpp"

namespace gravitas::daemon::driver {
namespace {

using plant::driver_abi::load_description_file;
using ::testing::HasSubstr;

const std::string kExample =
    std::string(GRAVITAS_SOURCE_DIR) + "/plant/driver/examples/two-link-description.toml";

void expect_same(const plant::DeviceDescription& a, const plant::DeviceDescription& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.period_s, b.period_s);
  EXPECT_EQ(a.gravity_m_per_s2, b.gravity_m_per_s2);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const auto& x = a.joints[j];
    const auto& y = b.joints[j];
    const std::string at = "joint " + std::to_string(j + 1);
    EXPECT_EQ(x.name, y.name) << at;
    EXPECT_EQ(x.placement.origin_m, y.placement.origin_m) << at;
    EXPECT_EQ(x.placement.rotation, y.placement.rotation) << at;
    EXPECT_EQ(x.com_direction, y.com_direction) << at;
    EXPECT_EQ(x.limit_min_v, y.limit_min_v) << at;
    EXPECT_EQ(x.limit_max_v, y.limit_max_v) << at;
    EXPECT_EQ(x.adc_min_v, y.adc_min_v) << at;
    EXPECT_EQ(x.adc_max_v, y.adc_max_v) << at;
    EXPECT_EQ(x.differentiator_gain_s, y.differentiator_gain_s) << at;
    EXPECT_EQ(x.velocity_limit_v_per_s, y.velocity_limit_v_per_s) << at;
    EXPECT_EQ(x.transmission.joint_drum_radius_m, y.transmission.joint_drum_radius_m) << at;
    EXPECT_EQ(x.transmission.motor_capstan_radius_m, y.transmission.motor_capstan_radius_m) << at;
    EXPECT_EQ(x.transmission.torque_constant_n_m_per_a, y.transmission.torque_constant_n_m_per_a)
        << at;
    EXPECT_EQ(x.transmission.current_limit_a, y.transmission.current_limit_a) << at;
    EXPECT_EQ(x.transmission.pretension_n, y.transmission.pretension_n) << at;
  }
}

std::string example_text() {
  std::ifstream in(kExample);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class DescriptionFile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string refusal(const std::string& text) const {
    const std::string path = write("bad.toml", text);
    try {
      (void)load_description_file(path);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  }
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_ = std::filesystem::temp_directory_path().string() + "/description-file-" +
                     std::to_string(::getpid());
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(DescriptionFile, TheExampleDescribesTwoLinkAsItsModelDoes) {
  expect_same(load_description_file(kExample), plant::load_device("two-link").description);
  const std::string model = std::string(GRAVITAS_SOURCE_DIR) + "/plant/devices/two-link.toml";
  expect_same(load_description_file(model), plant::load_device("two-link").description);
}

TEST_F(DescriptionFile, ABadFileIsRefusedNamingTheFileAndTheKey) {
  const std::string text = example_text();
  EXPECT_THAT(refusal(replace(text, "period_s = 0.001", "period_s = 0.001\nsubsteps = 2")),
              HasSubstr("bad.toml: key 'substeps' is not a known key"));
  EXPECT_THAT(refusal(replace(text, "  current_limit_a = 4.0\n", "")),
              HasSubstr("key 'joint[1].transmission.current_limit_a' is missing"));
  EXPECT_THAT(refusal(replace(text, "current_limit_a = 3.0", "current_limit_a = -3.0")),
              HasSubstr("bad.toml: driver description: joint[2].current_limit_a must be positive"));
  EXPECT_THAT(refusal(replace(text, "com_direction = [1.0, 0.0, 0.0]  #",
                              "com_direction = [0.0, 0.0, 0.0]  #")),
              HasSubstr("key 'joint[1].com_direction' must not be [0, 0, 0]"));
  EXPECT_THAT(refusal(replace(text, "limit_max_v = 7.5", "limit_max_v = 12.5")),
              HasSubstr("joint[1].limit_min_v joint limits must lie inside the ADC span"));
  EXPECT_THAT(refusal("name = [unclosed"), HasSubstr("bad.toml:1:"));
  EXPECT_THAT(refusal(replace(text, "period_s = 0.001", "period_s = 1.0")),
              HasSubstr("period_s must be within"));
}

TEST_F(DescriptionFile, ADriverThatDoesNotDescribeItsDeviceIsOpenedWithTheFile) {
  const auto library = DriverLibrary::load(SIMULATOR_DRIVER_PATH);
  DriverHardware hardware(library, "model=two-link; describe=false", kExample);
  expect_same(hardware.description(), plant::load_device("two-link").description);
  try {
    DriverHardware without(library, "model=two-link; describe=false", "");
    ADD_FAILURE() << "opened without a description";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("give its description file (or a device model)"));
  }
}

}  // namespace
}  // namespace gravitas::daemon::driver
