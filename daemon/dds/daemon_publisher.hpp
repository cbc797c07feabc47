#pragma once
// The daemon's writers: health (and its ROS 2 diagnostics twin), calibration results, progress.
// Used from the daemon's main thread only (progress also from cycle threads). A write that Fast
// DDS refuses is reported to the caller with its cause, never thrown: it is that device's error.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "daemon/dds/participant.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

class DaemonPublisher {
 public:
  DaemonPublisher(Participant& participant, const TopicSettings& settings);

  /// Publishes the latest verdict of each joint in `health`, then a DiagnosticArray holding the
  /// latest status of every joint of every device seen so far (the ROS topic keeps one sample).
  /// Returns what failed ("writing health failed: out of resources ..."), empty when all went.
  [[nodiscard]] std::string publish_health(const std::vector<gravitas::msg::JointHealth>& health);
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
  eprosima::fastdds::dds::DataWriter* health_;
  eprosima::fastdds::dds::DataWriter* result_;
  eprosima::fastdds::dds::DataWriter* progress_;
  eprosima::fastdds::dds::DataWriter* diagnostics_;
  std::map<std::pair<std::string, int>, gravitas::msg::JointHealth> latest_;
};

}  // namespace gravitas::daemon::dds
