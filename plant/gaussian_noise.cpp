#include "plant/gaussian_noise.hpp"

#include <cmath>

namespace gravitas::plant {
namespace {

// For 256 layers of equal area under exp(-x^2 / 2): the start of the tail and that area
// (Marsaglia and Tsang 2000, section 3).
constexpr double kTailStart = 3.6541528853610088;
constexpr double kLayerArea = 0.00492867323399;

double density(double x) { return std::exp(-0.5 * x * x); }

}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed) : engine_(seed) {
  x_[0] = kLayerArea / density(kTailStart);
  x_[1] = kTailStart;
  for (std::size_t i = 1; i + 1 < kLayers; ++i) {
    x_[i + 1] = std::sqrt(-2.0 * std::log(kLayerArea / x_[i] + density(x_[i])));
  }
  x_[kLayers] = 0.0;
  for (std::size_t i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
}

double GaussianNoise::uniform_open() {
  // 53 bits, shifted by half a step: never 0, never 1.
  return (static_cast<double>(engine_() >> 11U) + 0.5) * 0x1p-53;
}

std::optional<double> GaussianNoise::rare(std::size_t layer, double u) {
  if (layer == 0) {
    // Beyond kTailStart: Marsaglia's exponential rejection for the normal tail.
    double x = 0.0;
    double y = 0.0;
    do {
      x = -std::log(uniform_open()) / kTailStart;
      y = -std::log(uniform_open());
    } while (y + y < x * x);
    return u < 0.0 ? -(kTailStart + x) : kTailStart + x;
  }
  // In the wedge of layer `layer` between x_[layer + 1] and x_[layer]: accept under the curve.
  const double x = u * x_[layer];
  const double f_outer = std::exp(-0.5 * (x_[layer] * x_[layer] - x * x));
  const double f_inner = std::exp(-0.5 * (x_[layer + 1] * x_[layer + 1] - x * x));
  if (f_inner + uniform_open() * (f_outer - f_inner) < 1.0) return x;
  return std::nullopt;
}

}  // namespace gravitas::plant
