#pragma once
// Standard normal deviates for the simulated sensors' noise: Marsaglia and Tsang's ziggurat
// (J. Stat. Softw. 5(8), 2000) with 256 layers, in the floating-point form of Doornik ("An
// improved ziggurat method to generate normal random samples", 2005), on std::mt19937_64.
//
// Why not std::normal_distribution: its algorithm is the standard library's choice (libstdc++
// uses the polar method, others differ), so one seed gave a trace only on one library; and the
// polar method's log and square root per pair were an eighth of a plant step. The engine's
// output sequence is fixed by the C++ standard and this transformation is ours, so the stream
// no longer depends on the C++ library; like the dynamics' sin and cos, its last bits still
// follow the math library's exp and log (the layer table, the rare tail and wedge samples).
// Each deviate takes one 64-bit draw 99 % of the time.

#include <array>
#include <cstdint>
#include <optional>
#include <random>

namespace gravitas::plant {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed);

  /// One deviate of mean 0 and standard deviation 1.
  double operator()() {
    for (;;) {
      const std::uint64_t bits = engine_();
      const auto layer = static_cast<std::size_t>(bits & 0xFFU);
      // The top 53 bits as a uniform in [-1, 1); the low 8 chose the layer, so they are apart.
      const double u = static_cast<double>(bits >> 11U) * 0x1p-52 - 1.0;
      if (u < ratio_[layer] && u > -ratio_[layer]) return u * x_[layer];
      if (const std::optional<double> value = rare(layer, u)) return *value;
    }
  }

  /// The engine, for tests of the stream.
  [[nodiscard]] const std::mt19937_64& engine() const { return engine_; }

 private:
  static constexpr std::size_t kLayers = 256;
  /// The tail (layer 0), or the wedge of a layer beyond the rectangle below it; nothing when the
  /// point falls above the curve (then draw again).
  std::optional<double> rare(std::size_t layer, double u);
  double uniform_open();  ///< in (0, 1)

  std::mt19937_64 engine_;
  std::array<double, kLayers + 1> x_{};  ///< layer edges, x_[0] the base layer's pseudo-width
  std::array<double, kLayers> ratio_{};  ///< x_[i + 1] / x_[i]: inside it, no test needed
};

}  // namespace gravitas::plant
