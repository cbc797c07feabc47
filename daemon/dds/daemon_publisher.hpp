#pragma once
// The daemon's writers: health (and its ROS 2 diagnostics twin), calibration results, progress.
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

  /// Publishes the latest verdict of each joint in `health`, then a DiagnosticArray holding the
  /// latest status of every joint of every device seen so far (the ROS topic keeps one sample):
  /// always when settings.diagnostics_period is 0, else only when a joint's level changed or a
  /// joint is new (the caller republishes it every period). Returns what failed ("writing health
  /// failed: ..."), empty when every write went.
  [[nodiscard]] std::string publish_health(const std::vector<gravitas::msg::JointHealth>& health);
  /// Writes the DiagnosticArray of the latest status of every joint, stamped `stamp_ns`.
  [[nodiscard]] std::string publish_diagnostics(std::int64_t stamp_ns);
  [[nodiscard]] std::string publish_result(const gravitas::msg::CalibrationResult& result);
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
  eprosima::fastdds::dds::DataWriter* health_;
  eprosima::fastdds::dds::DataWriter* result_;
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
