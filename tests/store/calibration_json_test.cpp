// Round trips and key spelling of the calibration JSON contract.
#include "daemon/report/calibration_json.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "daemon/report/calibration_table.hpp"
#include "daemon/report/trial_table.hpp"
#include "estimator/joint_status.hpp"
#include "tests/store/random_result.hpp"

namespace gravitas::daemon::report {
namespace {

using estimator::JointStatus;
using nlohmann::json;

bool same_number(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same(const estimator::JointResult& a, const estimator::JointResult& b) {
  EXPECT_EQ(a.joint, b.joint);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.cause, b.cause);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_TRUE(same_number(a.gain_deg_per_v, b.gain_deg_per_v));
  EXPECT_TRUE(same_number(a.offset_deg, b.offset_deg));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(same_number(a.gain_ci95_deg_per_v[i], b.gain_ci95_deg_per_v[i]));
    EXPECT_TRUE(same_number(a.offset_ci95_deg[i], b.offset_ci95_deg[i]));
  }
  EXPECT_TRUE(same_number(a.converged_after_s, b.converged_after_s));
  EXPECT_TRUE(same_number(a.gravity_moment_n_m, b.gravity_moment_n_m));
  EXPECT_TRUE(same_number(a.inertia_kg_m2, b.inertia_kg_m2));
  EXPECT_TRUE(same_number(a.coulomb_friction_n_m, b.coulomb_friction_n_m));
  EXPECT_TRUE(same_number(a.viscous_friction_n_m_s_per_rad, b.viscous_friction_n_m_s_per_rad));
  ASSERT_EQ(a.polynomial.size(), b.polynomial.size());
  for (std::size_t i = 0; i < a.polynomial.size(); ++i) {
    EXPECT_TRUE(same_number(a.polynomial[i], b.polynomial[i]));
  }
  EXPECT_TRUE(same_number(a.torque_residual_rms_n_m, b.torque_residual_rms_n_m));
  EXPECT_TRUE(same_number(a.max_current_fraction, b.max_current_fraction));
  EXPECT_TRUE(same_number(a.reversal_distortion, b.reversal_distortion));
  EXPECT_TRUE(same_number(a.true_gain_deg_per_v, b.true_gain_deg_per_v));
  EXPECT_TRUE(same_number(a.true_offset_deg, b.true_offset_deg));
}

TEST(CalibrationJson, ContractKeysAreSpelledAsIssue3Says) {
  const auto result = test::random_result(7, 2, 3);
  const json object = to_json(result);
  for (const char* key : {"device", "seed", "status", "sim_time_s", "wall_time_s", "joints"}) {
    EXPECT_TRUE(object.contains(key)) << key;
  }
  const json& joint = object.at("joints").at(0);
  for (const char* key :
       {"joint", "status", "gain_deg_per_v", "offset_deg", "gain_ci95_deg_per_v", "offset_ci95_deg",
        "converged_after_s", "gravity_moment_n_m", "inertia_kg_m2", "coulomb_friction_n_m",
        "viscous_friction_n_m_s_per_rad", "torque_residual_rms_n_m", "true_gain_deg_per_v",
        "true_offset_deg", "polynomial", "reason", "max_current_fraction", "reversal_distortion"}) {
    EXPECT_TRUE(joint.contains(key)) << key;
  }
  EXPECT_EQ(joint.at("joint").get<int>(), 1);
  EXPECT_EQ(joint.at("gain_ci95_deg_per_v").size(), 2U);
}

TEST(CalibrationJson, NotAvailableBecomesNullAndBack) {
  estimator::CalibrationResult result;
  result.device = "two-link";
  result.status = "failed";
  estimator::JointResult joint;
  joint.joint = 2;
  joint.status = JointStatus::kUnobservable;
  joint.gain_deg_per_v = INFINITY;
  result.joints.push_back(joint);
  const json object = to_json(result);
  EXPECT_TRUE(object["joints"][0]["gain_deg_per_v"].is_null());
  EXPECT_TRUE(object["joints"][0]["offset_ci95_deg"][0].is_null());
  EXPECT_EQ(object["joints"][0]["status"], "unobservable");
  const auto back = calibration_from_json(json::parse(object.dump()));
  EXPECT_TRUE(std::isnan(back.joints[0].gain_deg_per_v));
  EXPECT_TRUE(std::isnan(back.joints[0].offset_ci95_deg[1]));
}

TEST(CalibrationJson, StatusNamesRoundTrip) {
  for (const auto status :
       {JointStatus::kConverged, JointStatus::kNotConverged, JointStatus::kDiverged,
        JointStatus::kSaturated, JointStatus::kUnobservable}) {
    EXPECT_EQ(estimator::parse_joint_status(estimator::joint_status_name(status)), status);
  }
  EXPECT_EQ(estimator::joint_status_name(JointStatus::kNotConverged), "not_converged");
  EXPECT_THROW((void)estimator::parse_joint_status("Converged"), std::invalid_argument);
}

// Every cause has one name, parsed back to itself; a result written before causes were
// recorded reads "none", an unknown name is refused with its key.
TEST(CalibrationJson, FailureCausesRoundTrip) {
  for (const estimator::FailureCause c : estimator::kAllFailureCauses) {
    EXPECT_EQ(estimator::failure_cause_from_string(estimator::to_string(c)), c);
  }
  EXPECT_EQ(estimator::to_string(estimator::FailureCause::kSensorStuck), "sensor_stuck");
  estimator::CalibrationResult r = test::random_result(3, 2, 0);
  json j = to_json(r);
  j["joints"][0].erase("cause");
  EXPECT_EQ(calibration_from_json(j).joints[0].cause, estimator::FailureCause::kNone);
  j["joints"][0]["cause"] = "gremlins";
  try {
    (void)calibration_from_json(j);
    ADD_FAILURE() << "an unknown cause was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cause"), std::string::npos) << e.what();
  }
}

TEST(CalibrationJson, RandomResultsRoundTripThroughText) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto result = test::random_result(seed, 1 + static_cast<int>(seed % 6), 20);
    const auto back = calibration_from_json(json::parse(to_json(result).dump()));
    EXPECT_EQ(back.device, result.device);
    EXPECT_EQ(back.seed, result.seed);
    EXPECT_EQ(back.method, result.method);
    EXPECT_EQ(back.status, result.status);
    EXPECT_EQ(back.sim_time_s, result.sim_time_s);
    EXPECT_EQ(back.wall_time_s, result.wall_time_s);
    ASSERT_EQ(back.joints.size(), result.joints.size());
    for (std::size_t j = 0; j < result.joints.size(); ++j) {
      expect_same(back.joints[j], result.joints[j]);
    }
    ASSERT_EQ(back.gravity_model.size(), result.gravity_model.size());
    for (std::size_t i = 0; i < result.gravity_model.size(); ++i) {
      EXPECT_EQ(back.gravity_model[i].joint, result.gravity_model[i].joint);
      EXPECT_EQ(back.gravity_model[i].direction, result.gravity_model[i].direction);
      EXPECT_TRUE(same_number(back.gravity_model[i].first_moment_kg_m,
                              result.gravity_model[i].first_moment_kg_m));
    }
    ASSERT_EQ(back.trace.size(), result.trace.size());
    for (std::size_t i = 0; i < result.trace.size(); ++i) {
      EXPECT_EQ(back.trace[i].time_s, result.trace[i].time_s);
      EXPECT_EQ(back.trace[i].phase, result.trace[i].phase);
      EXPECT_EQ(back.trace[i].joint, result.trace[i].joint);
      EXPECT_EQ(back.trace[i].parameters, result.trace[i].parameters);
    }
  }
}

TEST(CalibrationJson, LargeSeedSurvives) {
  auto result = test::random_result(3, 1, 0);
  result.seed = 18446744073709551615ULL;
  EXPECT_EQ(calibration_from_json(json::parse(to_json(result).dump())).seed, result.seed);
}

TEST(CalibrationJson, BadInputNamesTheKey) {
  json object = to_json(test::random_result(5, 2, 0));
  object["joints"][1].erase("offset_deg");
  try {
    (void)calibration_from_json(object);
    FAIL() << "accepted a joint without offset_deg";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("offset_deg"), std::string::npos) << error.what();
  }
  object = to_json(test::random_result(5, 2, 0));
  object["joints"][0]["status"] = "fine";
  EXPECT_THROW((void)calibration_from_json(object), std::invalid_argument);
  object = to_json(test::random_result(5, 2, 0));
  object["seed"] = -1;
  EXPECT_THROW((void)calibration_from_json(object), std::invalid_argument);
  EXPECT_THROW((void)calibration_from_json(json::array()), std::invalid_argument);
}

TEST(CalibrationJson, TraceCanBeLeftOut) {
  const auto result = test::random_result(9, 2, 5);
  EXPECT_FALSE(to_json(result, {.include_trace = false}).contains("trace"));
  EXPECT_EQ(to_json(result).at("trace").size(), 5U);
}

TEST(CalibrationTable, HasOneRowPerJointAndTheReasons) {
  auto result = test::random_result(11, 3, 0);
  result.joints[2].status = JointStatus::kDiverged;
  result.joints[2].reason = "tracking error grew";
  const std::string text = render_calibration_table(result);
  EXPECT_NE(text.find("diverged"), std::string::npos);
  EXPECT_NE(text.find("joint 3: tracking error grew"), std::string::npos);
  int lines = 0;
  for (const char c : text) {
    lines += c == '\n' ? 1 : 0;
  }
  EXPECT_EQ(lines, 1 + 1 + 3 + 1);
}

TEST(TrialTable, StatisticsMatchHandComputedValues) {
  std::vector<estimator::CalibrationResult> trials;
  const double gains[] = {-7.0, -8.0, -7.5};
  for (const double gain : gains) {
    estimator::CalibrationResult trial;
    trial.device = "two-link";
    estimator::JointResult joint;
    joint.joint = 1;
    joint.gain_deg_per_v = gain;
    joint.offset_deg = 1.0;
    joint.true_gain_deg_per_v = -7.6;
    joint.true_offset_deg = 1.5;
    trial.joints.push_back(joint);
    trials.push_back(trial);
  }
  trials[1].joints[0].offset_deg = estimator::kNotAvailable;
  const auto stats = trial_statistics(trials);
  ASSERT_EQ(stats.size(), 1U);
  EXPECT_DOUBLE_EQ(stats[0].gain_deg_per_v.mean, -7.5);
  EXPECT_DOUBLE_EQ(stats[0].gain_deg_per_v.max, -7.0);
  EXPECT_DOUBLE_EQ(stats[0].gain_deg_per_v.min, -8.0);
  EXPECT_DOUBLE_EQ(stats[0].gain_deg_per_v.std, 0.5);
  EXPECT_DOUBLE_EQ(stats[0].gain_deg_per_v.truth, -7.6);
  EXPECT_NEAR(stats[0].gain_deg_per_v.worst_abs_error, 0.6, 1e-12);
  EXPECT_EQ(stats[0].offset_deg.count, 2);
  EXPECT_DOUBLE_EQ(stats[0].offset_deg.std, 0.0);
  const std::string text = render_trial_table(trials);
  for (const char* label : {"truth", "mean", "max", "min", "std", "alpha1[deg/V]", "beta1[deg]"}) {
    EXPECT_NE(text.find(label), std::string::npos) << label;
  }
  const json object = trials_to_json(trials);
  EXPECT_EQ(object.at("trials").size(), 3U);
  EXPECT_DOUBLE_EQ(object.at("statistics")[0]["gain_deg_per_v"]["std"].get<double>(), 0.5);
}

}  // namespace
}  // namespace gravitas::daemon::report
