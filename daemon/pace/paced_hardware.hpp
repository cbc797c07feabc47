#pragma once
// A HardwareInterface decorator that paces the loop above it against the wall clock: before
// forwarding each write() it sleeps to that write's absolute deadline, deadline_k = start +
// k * period on CLOCK_MONOTONIC (clock_nanosleep with TIMER_ABSTIME), so sleeps never add up
// to drift. Any runner that has a HardwareInterface can wrap it (realtime_thread.hpp runs the
// loop on a SCHED_FIFO thread where permitted).
//
// Why write() and not read(): the write is the instant the command is latched (zero-order hold
// for the next period), the one moment of a period the device sees, so it is what must be
// periodic. read() returns the latest sample at once on a driver as on the simulator; pacing it
// would make the command's instant depend on the estimator's compute time per sample, which is
// exactly what the read-to-write latency figure measures instead.
//
// A write called after its deadline (the period's work overran) goes out at once and counts as
// a miss; whole periods that passed meanwhile are skipped (counted as misses too) and the next
// deadline stays on the grid, so a stall never makes the loop rush to catch up. A period that
// began with every joint braked (the previous write left all locked) counts its misses apart:
// the estimator's batch fits between phases stall the loop then, and a braked device does not
// move, so no sample is wrong.
//
// The decorator adds no heap use per call: its statistics are allocated in the constructor.
// Not thread-safe: one loop uses it, as it uses the device.

#include <cstdint>

#include "daemon/pace/pace_statistics.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::daemon::pace {

class PacedHardware final : public plant::HardwareInterface {
 public:
  /// `device` must outlive this object. Precondition: device.period_s() > 0, tolerance_s >= 0.
  PacedHardware(plant::HardwareInterface& device, double tolerance_s);

  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return device_.description();
  }
  plant::ReturnType read(plant::SensorReading& reading) override;
  /// Sleeps to this write's deadline (the first write sets the grid's start), then forwards.
  plant::ReturnType write(const plant::MotorCommand& command) override;
  plant::ReturnType lock(int joint) override { return device_.lock(joint); }
  plant::ReturnType unlock(int joint) override { return device_.unlock(joint); }
  [[nodiscard]] bool is_locked(int joint) const override { return device_.is_locked(joint); }

  /// The figures so far (valid at any time; complete once the loop has ended).
  [[nodiscard]] PaceFigures figures() const { return stats_.figures(); }

 private:
  plant::HardwareInterface& device_;
  PaceStatistics stats_;
  std::int64_t deadline_ns_ = 0;
  std::int64_t last_read_ns_ = -1;  ///< when the last read() returned; -1: none since a write
  bool braked_ = false;             ///< every joint was locked when the last write went out

  [[nodiscard]] bool all_braked() const;
};

/// CLOCK_MONOTONIC now, in ns.
[[nodiscard]] std::int64_t monotonic_ns();

/// Sleeps until `deadline_ns` on CLOCK_MONOTONIC (absolute; resumes after a signal).
void sleep_until_ns(std::int64_t deadline_ns);

}  // namespace gravitas::daemon::pace
