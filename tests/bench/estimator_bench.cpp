// Wall time of the estimator on the real simulator: one full two-link and six-dof calibration
// (friction identification, gains, offsets, refinements), and the cost of one controller plus
// composite-adaptive step. Run the release build: build/release/tests/bench/estimator_bench.
#include <benchmark/benchmark.h>

#include "estimator/calibration.hpp"
#include "estimator/composite_adaptive.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"

namespace {

using namespace gravitas;

void full_calibration(benchmark::State& state, const char* device) {
  const plant::DeviceModel model = plant::load_device(device);
  const estimator::CalibrationModel cm = estimator::make_calibration_model(
      model.description, estimator::options_for(estimator::Method::kDefault));
  estimator::CalibrationData data;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    plant::SimulatedHand hand(model, seed++);
    benchmark::DoNotOptimize(estimator::calibrate(cm, data, hand));
  }
}

void BM_TwoLinkCalibration(benchmark::State& state) { full_calibration(state, "two-link"); }
void BM_SixDofCalibration(benchmark::State& state) { full_calibration(state, "six-dof"); }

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
BENCHMARK(BM_SixDofCalibration)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_CompositeStep);
BENCHMARK_MAIN();
