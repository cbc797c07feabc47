// `gravitas check` end to end (the real binary): a healthy simulated unit exits 0, one with a
// fault injected after the reference sweep exits 3 and names the joint and cause, in the table
// and in JSON (csv and jsonl: one row per joint of each sweep); bad fault arguments are refused
// with a reason.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/store/process.hpp"

namespace {

using gravitas::test::run_process;

TEST(CheckCli, AHealthyUnitPassesAndExitsZero) {
  const auto r = run_process(GRAVITAS_CLI_PATH, {"check", "--seed", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("(reference sweep)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("needs calibration no"), std::string::npos) << r.out;
}

TEST(CheckCli, AFaultedJointNeedsAFullCalibrationAndExitsThree) {
  const auto r =
      run_process(GRAVITAS_CLI_PATH, {"check", "--seed", "2", "--fault", "sensor_gain",
                                      "--magnitude", "0.005", "--joint", "2", "--format", "json"});
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("calibration").at("status"), "ok");
  EXPECT_EQ(j.at("reference").at("reference"), true);
  const nlohmann::json& check = j.at("check");
  EXPECT_EQ(check.at("kind"), "check");
  EXPECT_EQ(check.at("status"), "failed");
  EXPECT_EQ(check.at("needs_calibration"), true);
  ASSERT_EQ(check.at("joints").size(), 2U);
  EXPECT_EQ(check.at("joints")[0].at("passed"), true);
  EXPECT_EQ(check.at("joints")[1].at("passed"), false);
  EXPECT_EQ(check.at("joints")[1].at("cause"), "gain_changed");
  EXPECT_GT(check.at("joints")[1].at("gain_drift").get<double>(), 0.003);
}

TEST(CheckCli, CsvAndJsonlHoldOneRowPerJointOfEachSweep) {
  const std::vector<std::string> faulted{
      "check", "--seed", "2", "--fault", "sensor_gain", "--magnitude", "0.005", "--joint", "2"};
  auto args = faulted;
  args.insert(args.end(), {"--format", "jsonl"});
  auto r = run_process(GRAVITAS_CLI_PATH, args);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(lines, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 4U) << r.out;  // two joints, reference then check
  EXPECT_EQ(rows[0].at("sweep"), "reference");
  EXPECT_EQ(rows[3].at("sweep"), "check");
  EXPECT_EQ(rows[3].at("joint"), 2);
  EXPECT_EQ(rows[3].at("cause"), "gain_changed");

  args = faulted;
  args.insert(args.end(), {"--format", "csv"});
  r = run_process(GRAVITAS_CLI_PATH, args);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  std::istringstream csv(r.out);
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("sweep,joint,", 0), 0U) << line;
  EXPECT_NE(line.find(",cause,"), std::string::npos) << line;
  int count = 0;
  while (std::getline(csv, line)) ++count;
  EXPECT_EQ(count, 4) << r.out;
  EXPECT_NE(r.out.find("check,"), std::string::npos) << r.out;
}

TEST(CheckCli, BadFaultArgumentsAreRefusedWithAReason) {
  auto r = run_process(GRAVITAS_CLI_PATH, {"check", "--fault", "sensor_stuck", "--magnitude", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("takes no --magnitude"), std::string::npos) << r.err;
  r = run_process(GRAVITAS_CLI_PATH, {"check", "--fault", "sensor_gain"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("needs a --magnitude"), std::string::npos) << r.err;
  r = run_process(GRAVITAS_CLI_PATH,
                  {"check", "--fault", "motor_torque", "--magnitude", "0.05", "--joint", "3"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("has joints 1 to 2"), std::string::npos) << r.err;
  r = run_process(GRAVITAS_CLI_PATH, {"check", "--fault", "gremlins"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("gremlins"), std::string::npos) << r.err;
}

}  // namespace
