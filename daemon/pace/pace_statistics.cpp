#include "daemon/pace/pace_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gravitas::daemon::pace {

namespace {

// Jitter beyond 20 ms (20 periods at 1 kHz) is counted in the overflow bin: its percentiles
// are then the exact maximum, which is all such a cycle needs to say.
constexpr std::int64_t kJitterBoundNs = 20'000'000;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

double PaceFigures::miss_fraction() const {
  return periods > 0 ? static_cast<double>(misses) / static_cast<double>(periods) : 0.0;
}

bool missed_deadline(std::int64_t deadline_ns, std::int64_t entered_ns, std::int64_t woke_ns,
                     std::int64_t tolerance_ns) {
  return entered_ns > deadline_ns || woke_ns > deadline_ns + tolerance_ns;
}

std::int64_t skipped_periods(std::int64_t deadline_ns, std::int64_t woke_ns,
                             std::int64_t period_ns) {
  return woke_ns > deadline_ns ? (woke_ns - deadline_ns) / period_ns : 0;
}

DurationHistogram::DurationHistogram(std::int64_t bound_ns) {
  if (bound_ns <= 0) {
    throw std::invalid_argument("DurationHistogram: the bound must be positive");
  }
  bins_.assign(static_cast<std::size_t>((bound_ns + kBinNs - 1) / kBinNs) + 1, 0);
}

void DurationHistogram::add(std::int64_t duration_ns) {
  const std::int64_t d = std::max<std::int64_t>(duration_ns, 0);
  const auto overflow = static_cast<std::int64_t>(bins_.size()) - 1;
  // Bin i holds durations in [i, i + 1) us, so its upper edge bounds everything in it.
  ++bins_[static_cast<std::size_t>(std::min(d / kBinNs, overflow))];
  ++count_;
  max_ns_ = std::max(max_ns_, d);
}

void DurationHistogram::clear() {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  max_ns_ = 0;
}

std::int64_t DurationHistogram::quantile_ns(double q) const {
  if (count_ == 0) {
    return 0;
  }
  // The rank of the q-quantile among count_ sorted samples (1-based, nearest rank).
  const auto rank = std::clamp<std::int64_t>(
      static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_))), 1, count_);
  std::int64_t seen = 0;
  for (std::size_t i = 0; i + 1 < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) {
      return std::min((static_cast<std::int64_t>(i) + 1) * kBinNs, max_ns_);
    }
  }
  return max_ns_;
}

PaceStatistics::PaceStatistics(std::int64_t period_ns, std::int64_t tolerance_ns)
    : period_ns_(period_ns), tolerance_ns_(tolerance_ns), jitter_(kJitterBoundNs) {
  if (period_ns <= 0 || tolerance_ns < 0) {
    throw std::invalid_argument(
        "PaceStatistics: the period must be positive and the tolerance not negative");
  }
}

void PaceStatistics::start(std::int64_t woke_ns) {
  started_ = true;
  first_ns_ = woke_ns;
  last_ns_ = woke_ns;
  writes_ = 1;
  periods_ = 0;
  misses_ = 0;
  braked_misses_ = 0;
  worst_latency_ns_ = 0;
  jitter_.clear();
}

std::int64_t PaceStatistics::period(std::int64_t deadline_ns, std::int64_t entered_ns,
                                    std::int64_t woke_ns, bool braked) {
  const std::int64_t skipped = skipped_periods(deadline_ns, woke_ns, period_ns_);
  ++writes_;
  periods_ += 1 + skipped;
  (braked ? braked_misses_ : misses_) +=
      (missed_deadline(deadline_ns, entered_ns, woke_ns, tolerance_ns_) ? 1 : 0) + skipped;
  jitter_.add(std::abs(woke_ns - last_ns_ - period_ns_));
  last_ns_ = woke_ns;
  // Absolute deadlines: the next one is a whole number of periods after the first write, so
  // a late wake-up shortens the next period instead of moving every later one.
  return deadline_ns + (1 + skipped) * period_ns_;
}

void PaceStatistics::latency(std::int64_t latency_ns) {
  worst_latency_ns_ = std::max(worst_latency_ns_, latency_ns);
}

PaceFigures PaceStatistics::figures() const {
  PaceFigures f;
  f.periods = periods_;
  f.writes = started_ ? writes_ : 0;
  f.misses = misses_;
  f.braked_misses = braked_misses_;
  f.jitter_p50_s = seconds(jitter_.quantile_ns(0.50));
  f.jitter_p99_s = seconds(jitter_.quantile_ns(0.99));
  f.jitter_max_s = seconds(jitter_.max_ns());
  f.worst_latency_s = seconds(worst_latency_ns_);
  f.elapsed_s = seconds(last_ns_ - first_ns_);
  f.period_s = seconds(period_ns_);
  f.tolerance_s = seconds(tolerance_ns_);
  return f;
}

}  // namespace gravitas::daemon::pace
