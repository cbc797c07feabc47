#pragma once
// The daemon's writers: health (and its ROS 2 diagnostics twin), calibration results, the active
// calibration of each device, progress.
// Used from the daemon's main thread only (progress also from cycle threads). A write that Fast
// DDS refuses is reported to the caller with its cause, never thrown: it is that device's error.

#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "daemon/dds/participant.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

class DaemonPublisher {
 public:
  DaemonPublisher(Participant& participant, const TopicSettings& settings);
  /// Deletes its writers (the participant outlives it).
  ~DaemonPublisher();
  DaemonPublisher(const DaemonPublisher&) = delete;
  DaemonPublisher& operator=(const DaemonPublisher&) = delete;

  /// Publishes the latest verdict of each joint in `health`. With settings.diagnostics_period
  /// 0 it then writes the DiagnosticArray of the latest status of every joint of every device
  /// seen so far (the ROS topic keeps one sample); otherwise the caller writes it: every period
  /// (publish_diagnostics) and, when a joint's level changed, at once (publish_level_changes).
  /// Returns what failed ("writing health failed: ..."), empty when every write went.
  [[nodiscard]] std::string publish_health(const std::vector<gravitas::msg::JointHealth>& health);
  /// Writes the DiagnosticArray, stamped `stamp_ns`.
  [[nodiscard]] std::string publish_diagnostics(std::int64_t stamp_ns);
  /// Writes the DiagnosticArray if a published joint changed its level since the last array,
  /// stamped with the newest verdict published since; several cycles' changes make one array.
  [[nodiscard]] std::string publish_level_changes();
  [[nodiscard]] std::string publish_result(const gravitas::msg::CalibrationResult& result);
  /// The version in effect on a device (one instance per device, the latest kept for late
  /// readers).
  [[nodiscard]] std::string publish_active(const gravitas::msg::ActiveCalibration& active);
  /// Best effort: a lost progress sample is not an error.
  void publish_progress(const gravitas::msg::Progress& progress);

  /// Latest health published, per (device id, joint).
  [[nodiscard]] const std::map<std::pair<std::string, int>, gravitas::msg::JointHealth>& latest()
      const {
    return latest_;
  }

 private:
  Participant* participant_;
  bool diagnostics_on_change_only_;
  bool level_changed_ = false;
  std::int64_t changed_stamp_ns_ = 0;
  eprosima::fastdds::dds::DataWriter* health_;
  eprosima::fastdds::dds::DataWriter* result_;
  eprosima::fastdds::dds::DataWriter* active_;
  eprosima::fastdds::dds::DataWriter* progress_;
  eprosima::fastdds::dds::DataWriter* diagnostics_;
  std::map<std::pair<std::string, int>, gravitas::msg::JointHealth> latest_;
};

/// Progress from cycle threads to whichever publisher is current (the daemon creates its writers
/// again when a reload changes their limits). Thread-safe.
class ProgressRelay {
 public:
  void set(DaemonPublisher* publisher) {
    std::lock_guard lock(mutex_);
    publisher_ = publisher;
  }
  void publish(const gravitas::msg::Progress& progress) {
    std::lock_guard lock(mutex_);
    if (publisher_ != nullptr) {
      publisher_->publish_progress(progress);
    }
  }

 private:
  std::mutex mutex_;
  DaemonPublisher* publisher_ = nullptr;
};

}  // namespace gravitas::daemon::dds
