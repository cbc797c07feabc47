#include "daemon/dds/daemon_publisher.hpp"

#include <stdexcept>

#include "daemon/dds/conversions.hpp"

namespace gravitas::daemon::dds {

namespace {

void write_or_throw(eprosima::fastdds::dds::DataWriter& writer, void* sample, const char* what) {
  if (!writer.write(sample)) {
    throw std::runtime_error(std::string("DDS: writing ") + what + " failed");
  }
}

}  // namespace

DaemonPublisher::DaemonPublisher(Participant& participant, const TopicSettings& settings)
    : participant_(&participant),
      health_(&participant.create_writer(Channel::kHealth, settings)),
      result_(&participant.create_writer(Channel::kCalibrationResult, settings)),
      progress_(&participant.create_writer(Channel::kProgress, settings)),
      diagnostics_(&participant.create_writer(Channel::kDiagnostics, settings)) {}

void DaemonPublisher::publish_health(const std::vector<gravitas::msg::JointHealth>& health) {
  std::int64_t stamp_ns = 0;
  for (const auto& joint : health) {
    gravitas::msg::JointHealth sample = joint;
    write_or_throw(*health_, &sample, "health");
    latest_[{joint.device_id(), joint.joint()}] = joint;
    stamp_ns = std::max(stamp_ns, joint.stamp_ns());
  }
  std::vector<gravitas::msg::JointHealth> all;
  all.reserve(latest_.size());
  for (const auto& [key, joint] : latest_) {
    all.push_back(joint);
  }
  auto array = to_diagnostics(all, stamp_ns);
  write_or_throw(*diagnostics_, &array, "diagnostics");
  participant_->assert_liveliness();
}

void DaemonPublisher::publish_result(const gravitas::msg::CalibrationResult& result) {
  gravitas::msg::CalibrationResult sample = result;
  write_or_throw(*result_, &sample, "calibration result");
}

void DaemonPublisher::publish_progress(const gravitas::msg::Progress& progress) {
  gravitas::msg::Progress sample = progress;
  progress_->write(&sample);
}

}  // namespace gravitas::daemon::dds
