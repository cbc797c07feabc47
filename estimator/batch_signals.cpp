#include "estimator/batch_signals.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gravitas::estimator {

void smooth_zero_phase(const std::vector<double>& x, double omega_rad_per_s, int stages,
                       double dt_s, std::vector<double>& out) {
  out = x;
  if (x.empty() || stages < 1) return;
  const double g = 1.0 - std::exp(-omega_rad_per_s * dt_s);
  // Up to kFused stages in one sweep: stage k filters stage k-1's output at the same sample, so
  // the arithmetic, and every bit of the result, is that of running the stages one after the
  // other, while their recurrences (each a chain of dependent operations) overlap; the state is
  // a local array, which the compiler keeps out of memory (a heap vector could alias `out`).
  // Every stage starts at rest on the edge sample: a stage at rest passes it unchanged.
  constexpr int kFused = 8;
  const auto sweep = [&](auto first, auto last) {
    for (int done = 0; done < stages; done += kFused) {
      const int count = std::min(kFused, stages - done);
      std::array<double, kFused> y{};
      y.fill(*first);
      for (auto it = first; it != last; ++it) {
        double in = *it;
        for (int k = 0; k < count; ++k) {
          auto& yk = y[static_cast<std::size_t>(k)];
          yk += g * (in - yk);
          in = yk;
        }
        *it = in;
      }
    }
  };
  sweep(out.begin(), out.end());
  sweep(out.rbegin(), out.rend());
}

Derivatives derivatives_at(const std::vector<double>& x, std::size_t i, double dt_s) {
  const std::size_t n = x.size();
  if (n < 3) return {};
  const std::size_t c = std::clamp<std::size_t>(i, 1, n - 2);
  return {(x[c + 1] - x[c - 1]) / (2.0 * dt_s), (x[c + 1] - 2.0 * x[c] + x[c - 1]) / (dt_s * dt_s)};
}

void differentiate(const std::vector<double>& x, double dt_s, std::vector<double>& rate,
                   std::vector<double>& acceleration) {
  const std::size_t n = x.size();
  rate.resize(n);
  acceleration.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Derivatives d = derivatives_at(x, i, dt_s);
    rate[i] = d.rate;
    acceleration[i] = d.acceleration;
  }
}

}  // namespace gravitas::estimator
