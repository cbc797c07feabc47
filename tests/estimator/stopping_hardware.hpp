#pragma once
// A HardwareInterface wrapper for stop tests: requests a stop when the `stop_at`-th command is
// written (-1: never), then counts the commands and reads that still reach the device.

#include <stop_token>

#include "plant/hardware_interface.hpp"

namespace gravitas::estimator {

class StoppingHardware final : public plant::HardwareInterface {
 public:
  StoppingHardware(plant::HardwareInterface& inner, long stop_at, std::stop_source& source)
      : inner_(inner), stop_at_(stop_at), source_(source) {}

  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return inner_.description();
  }
  plant::ReturnType read(plant::SensorReading& r) override {
    if (source_.stop_requested()) ++reads_after_stop;
    return inner_.read(r);
  }
  plant::ReturnType write(const plant::MotorCommand& c) override {
    if (source_.stop_requested()) ++writes_after_stop;
    if (++writes == stop_at_) source_.request_stop();
    return inner_.write(c);
  }
  plant::ReturnType lock(int joint) override { return inner_.lock(joint); }
  plant::ReturnType unlock(int joint) override { return inner_.unlock(joint); }
  [[nodiscard]] bool is_locked(int joint) const override { return inner_.is_locked(joint); }

  long writes = 0;
  long writes_after_stop = 0;
  long reads_after_stop = 0;

 private:
  plant::HardwareInterface& inner_;
  long stop_at_;
  std::stop_source& source_;
};

}  // namespace gravitas::estimator
