// The driver seam: the loader's checks on a plugin's table, and the simulator built as a plugin
// driven through the C ABI exactly as a real driver is. A calibration through the plugin must be
// the in-process simulator's bit for bit (same unit, same seed): the seam adds nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stop_token>
#include <string>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/driver/driver_hardware.hpp"
#include "daemon/driver/driver_library.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon::driver {
namespace {

using ::testing::HasSubstr;

std::string refusal_of(const std::string& path) {
  try {
    (void)DriverLibrary::load(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(DriverLibrary, LoadsTheSimulatorPluginAndChecksItsTable) {
  const auto library = DriverLibrary::load(SIMULATOR_DRIVER_PATH);
  EXPECT_EQ(library->api().abi_version, static_cast<std::uint32_t>(GRAVITAS_DRIVER_ABI_VERSION));
  EXPECT_EQ(library->name(), "gravitas-simulator");
}

TEST(DriverLibrary, RefusesAnotherAbiVersionNamingBoth) {
  const std::string why = refusal_of(BROKEN_VERSION_DRIVER_PATH);
  EXPECT_THAT(why, HasSubstr("ABI version 99"));
  EXPECT_THAT(why, HasSubstr("speaks version 1"));
  EXPECT_THAT(why, HasSubstr("rebuild the driver"));
}

TEST(DriverLibrary, RefusesATableWithAMissingCall) {
  EXPECT_THAT(refusal_of(BROKEN_MISSING_CALL_DRIVER_PATH), HasSubstr("has no `read` call"));
}

TEST(DriverLibrary, RefusesASharedObjectWithoutTheEntryPoint) {
  EXPECT_THAT(refusal_of(BROKEN_NO_ENTRY_DRIVER_PATH),
              HasSubstr("does not export gravitas_driver_entry"));
}

TEST(DriverLibrary, RefusesAMissingFileAndABareName) {
  EXPECT_THAT(refusal_of("/nonexistent/libnothing.so"), HasSubstr("cannot be loaded"));
  EXPECT_THAT(refusal_of("libgravitas-simulator.so"), HasSubstr("give the path"));
}

std::string open_refusal(const std::string& config) {
  try {
    DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH), config, "");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(opened)";
}

TEST(DriverHardware, ABadDriverConfigIsRefusedWithTheDriversReason) {
  EXPECT_THAT(open_refusal("seed=3"), HasSubstr("model is required"));
  EXPECT_THAT(open_refusal("model=two-link; seed=-1"), HasSubstr("non-negative integer"));
  EXPECT_THAT(open_refusal("model=two-link; colour=red"), HasSubstr("colour is not a key"));
  EXPECT_THAT(open_refusal("model=/nonexistent.toml"), HasSubstr("/nonexistent.toml"));
}

TEST(DriverHardware, ACalibrationThroughThePluginIsTheSimulatorsBitForBit) {
  const auto options = estimator::options_for(estimator::Method::kDefault);
  for (const std::uint64_t seed : {3ULL, 20261221ULL}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH),
                      "model=two-link; seed=" + std::to_string(seed), "");
    const auto through = cycle::calibrate_hardware(hw, seed, options);
    plant::SimulatedHand hand(plant::manufacture_unit(plant::load_device("two-link"), seed), seed);
    const auto direct = cycle::calibrate_hardware(hand, seed, options);
    ASSERT_EQ(through.status, "ok");
    ASSERT_EQ(through.joints.size(), direct.joints.size());
    EXPECT_EQ(through.sim_time_s, direct.sim_time_s);
    for (std::size_t j = 0; j < direct.joints.size(); ++j) {
      EXPECT_EQ(through.joints[j].gain_deg_per_v, direct.joints[j].gain_deg_per_v);
      EXPECT_EQ(through.joints[j].offset_deg, direct.joints[j].offset_deg);
      EXPECT_EQ(through.joints[j].status, direct.joints[j].status);
    }
  }
}

TEST(DriverHardware, MotionRefusedMovesNothingAndSaysWhy) {
  DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH),
                    "model=two-link; refuse_motion=an operator holds the handle", "");
  plant::SensorReading before;
  ASSERT_EQ(hw.read(before), plant::ReturnType::kOk);
  const auto r =
      cycle::calibrate_hardware(hw, 1, estimator::options_for(estimator::Method::kDefault));
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.interruption, estimator::Interruption::kMotionNotPermitted);
  EXPECT_THAT(r.interruption_reason, HasSubstr("an operator holds the handle"));
  EXPECT_EQ(r.sim_time_s, 0.0) << "a refused device must not be moved at all";
  plant::SensorReading after;
  ASSERT_EQ(hw.read(after), plant::ReturnType::kOk);
  EXPECT_EQ(after.time_s, before.time_s) << "no command reached the device";
  for (int j = 0; j < hw.joint_count(); ++j) EXPECT_TRUE(hw.is_locked(j));
}

TEST(DriverHardware, ATakeOverEndsTheCalibrationAtThatSampleWithEveryJointBraked) {
  // Take-over times spread over the whole two-link procedure (about 30 s of device time).
  std::mt19937_64 rng(1612);
  std::uniform_real_distribution<double> at(0.5, 28.0);
  for (int i = 0; i < 4; ++i) {
    const double take_over_s = at(rng);
    SCOPED_TRACE("take over at " + std::to_string(take_over_s) + " s (seed 1612)");
    DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH),
                      "model=two-link; seed=5; take_over_after_s=" + std::to_string(take_over_s),
                      "");
    const auto r =
        cycle::calibrate_hardware(hw, 5, estimator::options_for(estimator::Method::kDefault));
    ASSERT_TRUE(r.interrupted);
    EXPECT_EQ(r.interruption, estimator::Interruption::kTakenOver);
    EXPECT_THAT(r.interruption_reason, HasSubstr("taken over"));
    const double period = hw.period_s();
    EXPECT_GE(r.interrupted_at_s, take_over_s - 1e-9);
    EXPECT_LE(r.interrupted_at_s, take_over_s + period + 1e-9)
        << "the first refused command is the first after the take-over";
    EXPECT_EQ(r.sim_time_s, r.interrupted_at_s) << "no command after the take-over was seen";
    for (int j = 0; j < hw.joint_count(); ++j) EXPECT_TRUE(hw.is_locked(j)) << "joint " << j + 1;
    const auto permission = hw.is_motion_permitted();
    EXPECT_FALSE(permission.permitted);
  }
}

TEST(DriverHardware, CurrentsBeyondTheDescriptionsLimitNeverReachTheDriver) {
  DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH), "model=two-link", "");
  plant::MotorCommand command;
  command.current_a_amp = plant::JointVector::Constant(2, 0.1);
  command.current_b_amp = plant::JointVector::Constant(2, 0.1);
  ASSERT_EQ(hw.write(command), plant::ReturnType::kOk);
  EXPECT_EQ(hw.clipped_commands(), 0U);
  command.current_a_amp(1) = 1e3;
  command.current_b_amp(0) = std::nan("");
  ASSERT_EQ(hw.write(command), plant::ReturnType::kOk);
  EXPECT_EQ(hw.clipped_commands(), 1U);
  command.current_a_amp.resize(1);
  EXPECT_EQ(hw.write(command), plant::ReturnType::kError) << "a command of the wrong size";
}

TEST(DriverHardware, AnAppliedCalibrationReachesTheDevice) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("gravitas-applied-" + std::to_string(::getpid()) + ".txt");
  DriverHardware hw(DriverLibrary::load(SIMULATOR_DRIVER_PATH),
                    "model=two-link; applied_file=" + file.string(), "");
  estimator::CalibrationResult result;
  result.joints.resize(2);
  result.joints[0].joint = 1;
  result.joints[0].gain_deg_per_v = -7.5;
  result.joints[0].offset_deg = 12.25;
  result.joints[1].joint = 2;
  result.joints[1].gain_deg_per_v = 7.0;
  result.joints[1].offset_deg = -3.5;
  ASSERT_EQ(hw.apply_calibration(result, 4), calibration::ApplyStatus::kApplied);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("version 4"));
  EXPECT_THAT(text.str(), HasSubstr("joint 1 gain_deg_per_v -7.5 offset_deg 12.25"));
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace gravitas::daemon::driver
