#include "daemon/pace/paced_hardware.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace gravitas::daemon::pace {

namespace {

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

std::int64_t checked_period_ns(const plant::HardwareInterface& device) {
  const double period = device.period_s();
  if (!(period > 0.0) || !std::isfinite(period)) {
    throw std::invalid_argument("PacedHardware: the device's period must be positive");
  }
  return to_ns(period);
}

}  // namespace

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  // clock_nanosleep returns the error number; EINTR (a signal) sleeps on to the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

PacedHardware::PacedHardware(plant::HardwareInterface& device, double tolerance_s)
    : device_(device), stats_(checked_period_ns(device), to_ns(tolerance_s)) {}

plant::ReturnType PacedHardware::read(plant::SensorReading& reading) {
  const plant::ReturnType r = device_.read(reading);
  last_read_ns_ = monotonic_ns();
  return r;
}

bool PacedHardware::all_braked() const {
  for (int j = 0; j < device_.joint_count(); ++j) {
    if (!device_.is_locked(j)) {
      return false;
    }
  }
  return true;
}

plant::ReturnType PacedHardware::write(const plant::MotorCommand& command) {
  const std::int64_t entered = monotonic_ns();
  if (last_read_ns_ >= 0) {
    stats_.latency(entered - last_read_ns_);
    last_read_ns_ = -1;
  }
  if (!stats_.started()) {
    stats_.start(entered);
    deadline_ns_ = entered + stats_.period_ns();
  } else {
    std::int64_t woke = entered;
    if (entered < deadline_ns_) {
      sleep_until_ns(deadline_ns_);
      woke = monotonic_ns();
    }
    deadline_ns_ = stats_.period(deadline_ns_, entered, woke, braked_);
  }
  const plant::ReturnType r = device_.write(command);
  braked_ = all_braked();
  return r;
}

}  // namespace gravitas::daemon::pace
