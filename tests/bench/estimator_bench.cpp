// Wall time of the estimator on the real simulator: one full two-link and six-dof calibration
// (gains with friction, offsets, refinements, and the self-test probes; two-link also without
// the probes), one two-link quick check against a calibration and its reference sweep, and the
// cost of one controller plus composite-adaptive step. Run the release build:
// build/release/bin/estimator_bench.
#include <benchmark/benchmark.h>

#include "estimator/calibration.hpp"
#include "estimator/composite_adaptive.hpp"
#include "estimator/quick_check.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"

namespace {

using namespace gravitas;

void full_calibration(benchmark::State& state, const char* device, bool self_test_probes) {
  const plant::DeviceModel model = plant::load_device(device);
  estimator::CalibrationOptions options = estimator::options_for(estimator::Method::kDefault);
  if (!self_test_probes) {
    options.antagonism.current_a = 0.0;
    options.backlash.load_ratio = 0.0;
  }
  const estimator::CalibrationModel cm =
      estimator::make_calibration_model(model.description, options);
  estimator::CalibrationData data;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    plant::SimulatedHand hand(model, seed++);
    benchmark::DoNotOptimize(estimator::calibrate(cm, data, hand));
  }
}

// The default cycle: calibration plus the two self-test probes (antagonism test, backlash probe).
void BM_TwoLinkCalibration(benchmark::State& state) { full_calibration(state, "two-link", true); }
void BM_SixDofCalibration(benchmark::State& state) { full_calibration(state, "six-dof", true); }
// The calibration alone: both gains with their friction, offsets.
void BM_TwoLinkCalibrationWithoutProbes(benchmark::State& state) {
  full_calibration(state, "two-link", false);
}

// One quick check of a two-link unit (5 s of device time per joint) against its calibration and
// reference sweep, each on a fresh plant of the same unit as gravitasd runs them.
void BM_TwoLinkQuickCheck(benchmark::State& state) {
  const plant::DeviceModel model = plant::load_device("two-link");
  const estimator::CalibrationModel cm = estimator::make_calibration_model(
      model.description, estimator::options_for(estimator::Method::kDefault));
  estimator::CalibrationData data;
  plant::SimulatedHand calibrated(model, 1);
  const estimator::CalibrationResult last = estimator::calibrate(cm, data, calibrated);
  const estimator::QuickCheckOptions options;
  estimator::QuickCheckData check_data;
  const estimator::CheckResult reference =
      estimator::check(cm, options, check_data, calibrated, last, nullptr);
  std::uint64_t seed = 2;
  for (auto _ : state) {
    plant::SimulatedHand hand(model, seed++);
    benchmark::DoNotOptimize(estimator::check(cm, options, check_data, hand, last, &reference));
  }
}

// The estimator's share of one 1 kHz step: the composite law with the gain phase's 7 parameters.
void BM_CompositeStep(benchmark::State& state) {
  estimator::CompositeAdaptiveModel m;
  estimator::CompositeAdaptiveData d;
  estimator::initialise(m, d, 7);
  estimator::RegressorMatrix y(1, 7), w(1, 7);
  estimator::RowVector s(1), t(1);
  double x = 0.1;
  for (auto _ : state) {
    x = x * 0.999 + 0.001;
    for (int i = 0; i < 7; ++i) {
      y(0, i) = x + i;
      w(0, i) = x * i;
    }
    s(0) = x;
    t(0) = 2 * x;
    benchmark::DoNotOptimize(estimator::update(m, d, y, s, w, t));
  }
}

}  // namespace

BENCHMARK(BM_TwoLinkCalibration)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_TwoLinkCalibrationWithoutProbes)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_TwoLinkQuickCheck)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_SixDofCalibration)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_CompositeStep);
BENCHMARK_MAIN();
