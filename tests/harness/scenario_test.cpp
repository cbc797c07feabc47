// Scenario files: the documented keys parse, mistakes are refused with the file, key and reason,
// and ramps reach their magnitude at onset + ramp_cycles.
#include "daemon/harness/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "daemon/harness/harness_run.hpp"

namespace gravitas::daemon::harness {
namespace {

const char* kRamp = R"(
device = "two-link"
seed = 7
cycles = 40
[[fault]]
joint = 2
kind = "sensor_gain"
onset_cycle = 25
profile = "ramp"
magnitude = 0.01
ramp_cycles = 5
)";

std::string error_of(const std::string& text) {
  try {
    (void)parse_scenario(text, "s.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ParsesTheDocumentedKeys) {
  const Scenario s = parse_scenario(kRamp, "s.toml");
  EXPECT_EQ(s.device, "two-link");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.cycles, 40);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].joint, 2);
  EXPECT_EQ(s.faults[0].kind, plant::FaultKind::kSensorGain);
  EXPECT_EQ(s.faults[0].ramp_cycles, 5);
  EXPECT_FALSE(magnitude_at(s.faults[0], 24).has_value());
  EXPECT_DOUBLE_EQ(*magnitude_at(s.faults[0], 25), 0.0);
  EXPECT_DOUBLE_EQ(*magnitude_at(s.faults[0], 27), 0.004);
  EXPECT_DOUBLE_EQ(*magnitude_at(s.faults[0], 30), 0.01);
  EXPECT_DOUBLE_EQ(*magnitude_at(s.faults[0], 39), 0.01);
}

TEST(Scenario, NoiseRampsFromTheNominalNoise) {
  ScenarioFault f;
  f.kind = plant::FaultKind::kSensorNoise;
  f.profile = plant::FaultProfile::kRamp;
  f.magnitude = 5.0;
  f.onset_cycle = 10;
  f.ramp_cycles = 4;
  EXPECT_DOUBLE_EQ(*magnitude_at(f, 10), 1.0);
  EXPECT_DOUBLE_EQ(*magnitude_at(f, 12), 3.0);
  EXPECT_DOUBLE_EQ(*magnitude_at(f, 20), 5.0);
}

TEST(Scenario, TheDocumentedMinimumIsReachedWhereTheRampCrossesIt) {
  ScenarioFault f;
  f.kind = plant::FaultKind::kSensorGain;  // documented minimum 0.5 %
  f.profile = plant::FaultProfile::kRamp;
  f.magnitude = -0.01;  // a loss counts by its size
  f.onset_cycle = 25;
  f.ramp_cycles = 5;
  EXPECT_EQ(minimum_reached_cycle(f, 40), 28);  // 0.004 at 27, 0.006 at 28
  EXPECT_FALSE(minimum_reached_cycle(f, 28).has_value());
  f.profile = plant::FaultProfile::kStep;
  f.magnitude = 0.004;  // below the minimum: never reached
  EXPECT_FALSE(minimum_reached_cycle(f, 40).has_value());
  f.kind = plant::FaultKind::kSensorStuck;  // no magnitude: the onset
  EXPECT_EQ(minimum_reached_cycle(f, 40), 25);
}

TEST(Scenario, MistakesAreRefusedWithFileKeyAndReason) {
  std::string e = error_of(
      std::string(kRamp).replace(std::string(kRamp).find("sensor_gain"), 11, "sensor_gian"));
  EXPECT_NE(e.find("s.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("fault[1].kind"), std::string::npos) << e;
  EXPECT_NE(e.find("sensor_gian"), std::string::npos) << e;

  e = error_of(
      "device = \"two-link\"\nseed = 1\ncycles = 10\n[[fault]]\njoint = 1\n"
      "kind = \"sensor_stuck\"\nonset_cycle = 3\nmagnitude = 2.0\n");
  EXPECT_NE(e.find("is not taken by sensor_stuck"), std::string::npos) << e;

  e = error_of(
      "device = \"two-link\"\nseed = 1\ncycles = 10\n[[fault]]\njoint = 1\n"
      "kind = \"sensor_gain\"\nonset_cycle = 30\nmagnitude = 0.1\n");
  EXPECT_NE(e.find("onset_cycle"), std::string::npos) << e;

  e = error_of(
      "device = \"two-link\"\nseed = 1\ncycles = 10\n[[fault]]\njoint = 1\n"
      "kind = \"sensor_gain\"\nonset_cycle = 3\nprofile = \"ramp\"\nmagnitude = 0.1\n");
  EXPECT_NE(e.find("ramp_cycles"), std::string::npos) << e;

  e = error_of("device = \"two-link\"\nseeds = 1\ncycles = 10\n");
  EXPECT_NE(e.find("'seeds' is not a known key"), std::string::npos) << e;

  e = error_of("device = \"two-link\"\nseed = 1\ncycles = [\n");
  EXPECT_NE(e.find("not valid TOML"), std::string::npos) << e;
}

// `profile = 5` became "step" and inf magnitudes were taken: a wrong type or an unknown value
// is an error naming the key and the file.
TEST(Scenario, WrongTypesAndNonFiniteOrMeaninglessNumbersAreRefused) {
  const std::string base = "device = \"two-link\"\nseed = 1\ncycles = 4\n";
  const std::string fault = "[[fault]]\njoint = 1\nonset_cycle = 0\n";
  struct Case {
    std::string text, needle;
  };
  const std::vector<Case> cases{
      {base + fault + "kind = \"sensor_gain\"\nmagnitude = 0.1\nprofile = 5\n",
       "s.toml: key 'fault[1].profile' must be a string"},
      {base + fault + "kind = \"sensor_gain\"\nmagnitude = 0.1\nprofile = \"sine\"\n",
       "s.toml: key 'fault[1].profile' must be \"step\" or \"ramp\", not \"sine\""},
      {base + fault + "kind = 5\n", "s.toml: key 'fault[1].kind' must be a string"},
      {"device = 5\nseed = 1\ncycles = 4\n", "s.toml: key 'device' must be a string"},
      {base + "description = 5\n", "s.toml: key 'description' must be a string"},
      {base + fault + "kind = \"sensor_gain\"\nmagnitude = inf\n",
       "s.toml: key 'fault[1].magnitude' must be a finite number"},
      {base + fault + "kind = \"sensor_offset\"\nmagnitude = nan\n",
       "s.toml: key 'fault[1].magnitude' must be a finite number"},
      {base + fault + "kind = \"sensor_gain\"\nmagnitude = \"0.1\"\n",
       "s.toml: key 'fault[1].magnitude' must be a number"},
      {base + fault + "kind = \"motor_torque\"\nmagnitude = 1.0\n",
       "s.toml: key 'fault[1].magnitude' is 1: for motor_torque, magnitude is the fraction lost "
       "and "
       "must be in [0, 1)"},
      {base + fault + "kind = \"tendon_stiffness\"\nmagnitude = -0.5\n",
       "s.toml: key 'fault[1].magnitude' is -0.5: for tendon_stiffness, magnitude is the fraction"},
      {base + fault + "kind = \"sensor_noise\"\nmagnitude = -2\n",
       "is -2: for sensor_noise, magnitude is a multiple of the nominal noise and must be >= 1"},
      {base + fault + "kind = \"tendon_friction\"\nmagnitude = -3\n",
       "is -3: for tendon_friction, magnitude must be >= 0"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.needle), std::string::npos) << c.text << "\n-> " << e;
  }
  EXPECT_NO_THROW((void)parse_scenario(
      base + fault + "kind = \"motor_torque\"\nmagnitude = 0.9\nprofile = \"step\"\n", "s"));
}

// A scenario file, or its device file, of /dev/zero was read until memory ran out.
TEST(Scenario, ScenarioAndDeviceFilesAreBoundedAndNamed) {
  try {
    (void)load_scenario("/dev/zero");
    ADD_FAILURE() << "read /dev/zero as a scenario";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario file '/dev/zero': is not a regular file"),
              std::string::npos)
        << e.what();
  }
  const Scenario s = parse_scenario("device = \"/dev/zero\"\nseed = 1\ncycles = 2\n", "z.toml");
  try {
    (void)load_scenario_device(s);
    ADD_FAILURE() << "read /dev/zero as a device";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("z.toml: key 'device'"), std::string::npos) << what;
    EXPECT_NE(what.find("device file '/dev/zero': is not a regular file"), std::string::npos)
        << what;
  }
}

TEST(Scenario, TheLibraryParses) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(GRAVITAS_SCENARIO_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_EQ(s.device, "two-link");
    ++count;
  }
  EXPECT_GE(count, 40);
}

}  // namespace
}  // namespace gravitas::daemon::harness
