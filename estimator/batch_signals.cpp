#include "estimator/batch_signals.hpp"

#include <array>
#include <cmath>

namespace gravitas::estimator {

void smooth_zero_phase(const std::vector<double>& x, double omega_rad_per_s, int stages,
                       double dt_s, std::vector<double>& out) {
  out = x;
  if (x.empty() || stages < 1) return;
  const double g = 1.0 - std::exp(-omega_rad_per_s * dt_s);
  // Every stage in one sweep each way: stage k filters stage k-1's output at the same sample, so
  // the arithmetic, and every bit of the result, is that of running the stages one after the
  // other, while their recurrences (each a chain of dependent operations) overlap. Every stage
  // starts at rest on the edge sample: a stage at rest passes it unchanged.
  constexpr int kFused = 8;
  if (stages <= kFused) {
    std::array<double, kFused> y{};
    y.fill(out.front());
    for (double& v : out) {
      double in = v;
      for (int k = 0; k < stages; ++k) {
        auto& yk = y[static_cast<std::size_t>(k)];
        yk += g * (in - yk);
        in = yk;
      }
      v = in;
    }
    y.fill(out.back());
    for (auto it = out.rbegin(); it != out.rend(); ++it) {
      double in = *it;
      for (int k = 0; k < stages; ++k) {
        auto& yk = y[static_cast<std::size_t>(k)];
        yk += g * (in - yk);
        in = yk;
      }
      *it = in;
    }
    return;
  }
  for (int k = 0; k < stages; ++k) {
    double y = out.front();
    for (double& v : out) {
      y += g * (v - y);
      v = y;
    }
  }
  for (int k = 0; k < stages; ++k) {
    double y = out.back();
    for (auto it = out.rbegin(); it != out.rend(); ++it) {
      y += g * (*it - y);
      *it = y;
    }
  }
}

void differentiate(const std::vector<double>& x, double dt_s, std::vector<double>& rate,
                   std::vector<double>& acceleration) {
  const std::size_t n = x.size();
  rate.assign(n, 0.0);
  acceleration.assign(n, 0.0);
  if (n < 3) return;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    rate[i] = (x[i + 1] - x[i - 1]) / (2.0 * dt_s);
    acceleration[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / (dt_s * dt_s);
  }
  rate[0] = rate[1];
  rate[n - 1] = rate[n - 2];
  acceleration[0] = acceleration[1];
  acceleration[n - 1] = acceleration[n - 2];
}

}  // namespace gravitas::estimator
