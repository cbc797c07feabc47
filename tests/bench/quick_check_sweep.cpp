// The quick check's figures over seeded units: calibrates each unit and takes its reference
// sweep, then checks it healthy (no faults given) or once per given fault (each on a fresh unit,
// injected after the reference), and prints one CSV row per checked joint. The thresholds in
// estimator/quick_check.hpp and the figures in docs/ESTIMATOR.md come from this tool:
//   build/release/bin/quick_check_sweep DEVICE FIRST_SEED LAST_SEED [KIND:MAGNITUDE:JOINT ...]
// (JOINT 1-based; e.g. sensor_gain:0.01:1). The healthy rows measure false failures and the
// check's own spread, the faulted rows detection. QC_PERIOD, QC_SOFT and QC_PERIODS in the
// environment override the sweep's period, soft start and number of periods; QC_WHY=1 prints
// the reason of each unit's failed calibration joints to stderr, and QC_ANTAG_MAX=1e-9 with it
// every joint's antagonism imbalance (each joint then fails that test, so nothing is checked). Each
// seed is one unit (plant::manufacture_unit) with its own noise; the check runs on a fresh plant of
// that unit (at rest, other noise), as gravitasd's cycles do, or with QC_SAME=1 on the calibrated
// plant.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/calibration.hpp"
#include "estimator/quick_check.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"

namespace {

using namespace gravitas;

// Offset of the noise seed of the plant a check runs on from the calibration's.
constexpr std::uint64_t kLaterNoiseSeed = 1000003;

plant::FaultSpec parse_fault(const std::string& text) {
  const auto a = text.find(':');
  const auto b = text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos) {
    throw std::invalid_argument("fault '" + text + "': expected KIND:MAGNITUDE:JOINT");
  }
  const auto kind = plant::fault_kind_from_string(text.substr(0, a));
  if (!kind) throw std::invalid_argument("fault '" + text + "': unknown kind");
  plant::FaultSpec f;
  f.kind = *kind;
  f.magnitude = std::stod(text.substr(a + 1, b - a - 1));
  f.joint = std::stoi(text.substr(b + 1)) - 1;
  return f;
}

void print(std::uint64_t seed, const std::string& fault, const estimator::CheckResult& r,
           double wall_s) {
  for (const estimator::JointCheck& c : r.joints) {
    if (!c.checked) continue;
    std::printf("%llu,%s,%d,%d,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3f,%.6f\n",
                static_cast<unsigned long long>(seed), fault.c_str(), c.joint, c.passed ? 1 : 0,
                std::string(estimator::to_string(c.cause)).c_str(),
                std::string(estimator::to_string(c.self_test)).c_str(), c.gain_drift,
                c.offset_drift_deg, c.gravity_drift, c.friction_drift, c.residual_growth,
                c.gain_change, c.sim_time_s, wall_s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s DEVICE FIRST_SEED LAST_SEED [KIND:MAGNITUDE:JOINT ...]\n",
                 argv[0]);
    return 2;
  }
  try {
    const plant::DeviceModel device = plant::load_device(argv[1]);
    const std::uint64_t first = std::stoull(argv[2]);
    const std::uint64_t last = std::stoull(argv[3]);
    std::vector<std::pair<std::string, plant::FaultSpec>> faults;
    for (int i = 4; i < argc; ++i) faults.emplace_back(argv[i], parse_fault(argv[i]));
    estimator::CalibrationOptions copts = estimator::options_for(estimator::Method::kDefault);
    if (const char* v = std::getenv("QC_ANTAG_MAX")) copts.antagonism.max_fraction = std::stod(v);
    const estimator::CalibrationModel model =
        estimator::make_calibration_model(device.description, copts);
    estimator::QuickCheckOptions options = estimator::quick_check_options_for(model.description);
    if (const char* v = std::getenv("QC_PERIOD")) options.period_s = std::stod(v);
    if (const char* v = std::getenv("QC_SOFT")) options.soft_start_s = std::stod(v);
    if (const char* v = std::getenv("QC_PERIODS")) options.periods = std::stoi(v);
    estimator::CalibrationData data;
    estimator::QuickCheckData check_data;
    std::printf(
        "seed,fault,joint,passed,cause,self_test,gain_drift,offset_drift_deg,gravity_drift,"
        "friction_drift,residual_growth,gain_change,sim_time_s,wall_s\n");
    // A fresh unit per fault: some faults (a broken tendon) leave the arm where a later check
    // would start differently.
    const auto unit_check = [&](std::uint64_t seed, const std::string& name,
                                const plant::FaultSpec* fault) {
      // The seed is the unit (manufacturing variation) and its noise, as in gravitasd.
      const plant::DeviceModel unit = plant::manufacture_unit(device, seed);
      plant::SimulatedHand hand(unit, seed);
      estimator::CalibrationResult calibration = estimator::calibrate(model, data, hand);
      calibration.seed = seed;
      if (calibration.status != "ok") {
        // The cause column: the calibration's status and each failed joint's cause.
        std::string why = calibration.status;
        for (const estimator::JointResult& j : calibration.joints) {
          if (j.cause != estimator::FailureCause::kNone &&
              j.status != estimator::JointStatus::kUnobservable) {
            why += " joint " + std::to_string(j.joint) + " " +
                   std::string(estimator::to_string(j.cause));
            if (std::getenv("QC_WHY") != nullptr)
              std::fprintf(stderr, "%llu %d %s\n", static_cast<unsigned long long>(seed), j.joint,
                           j.reason.c_str());
          }
        }
        std::printf("%llu,calibration_failed,0,0,%s,,,,,,,,,\n",
                    static_cast<unsigned long long>(seed), why.c_str());
        return;
      }
      const estimator::CheckResult reference =
          estimator::check(model, options, check_data, hand, calibration, nullptr);
      if (reference.status != "ok") {
        print(seed, "reference_failed", reference, 0.0);
        return;
      }
      // The check runs on a fresh plant of the same unit with other noise, as gravitasd's cycles
      // do; QC_SAME=1 checks the calibrated plant itself.
      std::optional<plant::SimulatedHand> fresh;
      if (std::getenv("QC_SAME") == nullptr) fresh.emplace(unit, seed + kLaterNoiseSeed);
      plant::SimulatedHand& checked = fresh ? *fresh : hand;
      if (fault != nullptr) {
        plant::FaultSpec spec = *fault;
        spec.onset_s = checked.state().time_s;
        checked.inject(spec);
      }
      const auto start = std::chrono::steady_clock::now();
      const estimator::CheckResult r =
          estimator::check(model, options, check_data, checked, calibration, &reference);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      print(seed, name, r, wall);
    };
    for (std::uint64_t seed = first; seed <= last; ++seed) {
      if (faults.empty()) unit_check(seed, "healthy", nullptr);
      for (const auto& [name, spec] : faults) unit_check(seed, name, &spec);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quick_check_sweep: %s\n", e.what());
    return 1;
  }
  return 0;
}
