#pragma once
// The regressor filter: a cascade of identical first-order lags omega / (p + omega), discretised
// exactly for a zero-order-held input. Filtering the torque and every regressor column with the
// same filter keeps the linear model intact while removing the need for acceleration (the filtered
// position's first and second derivatives come from the cascade's own states), the analog
// differentiator's lag and most of the sensor noise.

#include <array>

#include "estimator/fixed_types.hpp"

namespace gravitas::estimator {

inline constexpr int kMaxLagStages = 4;
inline constexpr int kMaxFilterChannels = 24;

struct LagFilterModel {
  double omega_rad_per_s = 30.0;
  int stages = 2;  ///< >= 2 (the second derivative needs two stages), <= kMaxLagStages
  double dt_s = 1e-3;
  double gain = 0.0;  ///< 1 - exp(-omega dt), set by make_lag_filter

  /// Throws std::invalid_argument on omega <= 0, dt <= 0 or stages outside [2, kMaxLagStages].
  static LagFilterModel make(double omega_rad_per_s, int stages, double dt_s);
};

/// State of `channels` independent cascades; channel 0 conventionally carries the position.
struct LagFilterData {
  int channels = 0;
  std::array<std::array<double, kMaxLagStages>, kMaxFilterChannels> state{};
  bool initialised = false;
};

/// Resets all channels to rest at the given inputs (avoids a start-up transient).
void reset(const LagFilterModel& model, LagFilterData& data,
           const Eigen::Ref<const Eigen::VectorXd>& inputs);

/// Advances every channel by one sample of `inputs` (size channels).
void step(const LagFilterModel& model, LagFilterData& data,
          const Eigen::Ref<const Eigen::VectorXd>& inputs);

[[nodiscard]] inline double output(const LagFilterModel& model, const LagFilterData& data,
                                   int channel) {
  return data.state[static_cast<std::size_t>(channel)][static_cast<std::size_t>(model.stages - 1)];
}
/// d/dt of the filtered channel (from the last two stages).
[[nodiscard]] double output_rate(const LagFilterModel& model, const LagFilterData& data,
                                 int channel, double input);
/// d2/dt2 of the filtered channel.
[[nodiscard]] double output_acceleration(const LagFilterModel& model, const LagFilterData& data,
                                         int channel, double input);

}  // namespace gravitas::estimator
