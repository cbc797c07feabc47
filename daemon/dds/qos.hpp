#pragma once
// Every QoS the daemon and its clients use, in one place, so that writers and readers always
// match and the interoperability rules are applied once.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "daemon/dds/network_settings.hpp"

namespace gravitas::daemon::dds {

/// The daemon's topics.
enum class Channel {
  kHealth,             ///< keyed (device, joint); RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
  kCalibrationResult,  ///< keyed (device); one sample per cycle; RELIABLE, TRANSIENT_LOCAL
  kActiveCalibration,  ///< keyed (device); the version in effect; RELIABLE, TRANSIENT_LOCAL
  kProgress,           ///< keyed (device); BEST_EFFORT, VOLATILE stream during a cycle
  kCommandRequest,     ///< keyless; RELIABLE, VOLATILE, KEEP_ALL
  kCommandReply,       ///< keyless; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 32
  kDiagnostics,        ///< ROS 2 rt/diagnostics; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
};

[[nodiscard]] const char* topic_name(Channel channel);
[[nodiscard]] const char* type_name(Channel channel);

/// The instance capacity the daemon creates its endpoints with for `devices` devices of `joints`
/// joints in all: each count rounded up to a power of two, at least 16, so that a reload adding
/// a few devices usually keeps the running writers.
[[nodiscard]] FleetSize fleet_capacity(std::size_t devices, std::size_t joints);

/// Participant QoS: transports and discovery per `network` (localhost only by default); with
/// network.security, the builtin DDS Security plugins on those files (checked beforehand:
/// security.hpp).
[[nodiscard]] eprosima::fastdds::dds::DomainParticipantQos participant_qos(
    const NetworkSettings& network, const std::string& name);

/// Every endpoint's resource limits are explicit: instances from settings.fleet (keyed topics),
/// samples per instance = the history depth (KEEP_LAST) or a fixed queue (KEEP_ALL).
[[nodiscard]] eprosima::fastdds::dds::DataWriterQos writer_qos(Channel channel,
                                                               const TopicSettings& settings);
/// Readers of health declare the writer dead after settings.liveliness_lease; a daemon offering a
/// longer lease than its readers request does not match them.
[[nodiscard]] eprosima::fastdds::dds::DataReaderQos reader_qos(Channel channel,
                                                               const TopicSettings& settings);

}  // namespace gravitas::daemon::dds
