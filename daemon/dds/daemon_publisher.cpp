#include "daemon/dds/daemon_publisher.hpp"

#include <algorithm>
#include <string>

#include "daemon/dds/conversions.hpp"

namespace gravitas::daemon::dds {

namespace {

// Empty when written, else "writing <what> failed: <cause>".
std::string write_status(eprosima::fastdds::dds::DataWriter& writer, void* sample,
                         const char* what) {
  const ReturnCode_t code = writer.write(sample, eprosima::fastdds::dds::HANDLE_NIL);
  if (code == ReturnCode_t::RETCODE_OK) {
    return {};
  }
  return std::string("writing ") + what + " failed: " + return_code_text(code);
}

void append(std::string& errors, const std::string& error) {
  if (!error.empty() && errors.find(error) == std::string::npos) {
    errors += (errors.empty() ? "" : "; ") + error;
  }
}

}  // namespace

DaemonPublisher::DaemonPublisher(Participant& participant, const TopicSettings& settings)
    : participant_(&participant),
      diagnostics_on_change_only_(settings.diagnostics_period.count() > 0),
      health_(&participant.create_writer(Channel::kHealth, settings)),
      result_(&participant.create_writer(Channel::kCalibrationResult, settings)),
      active_(&participant.create_writer(Channel::kActiveCalibration, settings)),
      progress_(&participant.create_writer(Channel::kProgress, settings)),
      diagnostics_(&participant.create_writer(Channel::kDiagnostics, settings)) {}

DaemonPublisher::~DaemonPublisher() {
  for (auto* writer : {health_, result_, active_, progress_, diagnostics_}) {
    participant_->delete_writer(*writer);
  }
}

std::string DaemonPublisher::publish_health(const std::vector<gravitas::msg::JointHealth>& health) {
  std::string errors;
  for (const auto& joint : health) {
    gravitas::msg::JointHealth sample = joint;
    append(errors, write_status(*health_, &sample, "health"));
    const auto key = std::make_pair(joint.device_id(), joint.joint());
    const auto before = latest_.find(key);
    if (before != latest_.end() && before->second.level() != joint.level()) {
      level_changed_ = true;
    }
    latest_[key] = joint;
    changed_stamp_ns_ = std::max(changed_stamp_ns_, joint.stamp_ns());
  }
  if (!diagnostics_on_change_only_) {
    append(errors, publish_diagnostics(changed_stamp_ns_));
  }
  participant_->assert_liveliness();
  return errors;
}

std::string DaemonPublisher::publish_level_changes() {
  return level_changed_ ? publish_diagnostics(changed_stamp_ns_) : std::string();
}

std::string DaemonPublisher::publish_diagnostics(std::int64_t stamp_ns) {
  level_changed_ = false;
  changed_stamp_ns_ = 0;
  std::vector<gravitas::msg::JointHealth> all;
  all.reserve(latest_.size());
  for (const auto& [key, joint] : latest_) {
    all.push_back(joint);
  }
  auto array = to_diagnostics(all, stamp_ns);
  return write_status(*diagnostics_, &array, "diagnostics");
}

std::string DaemonPublisher::publish_result(const gravitas::msg::CalibrationResult& result) {
  gravitas::msg::CalibrationResult sample = result;
  return write_status(*result_, &sample, "calibration result");
}

std::string DaemonPublisher::publish_active(const gravitas::msg::ActiveCalibration& active) {
  gravitas::msg::ActiveCalibration sample = active;
  return write_status(*active_, &sample, "active calibration");
}

void DaemonPublisher::publish_progress(const gravitas::msg::Progress& progress) {
  gravitas::msg::Progress sample = progress;
  progress_->write(&sample);
}

}  // namespace gravitas::daemon::dds
