#include "daemon/dds/qos.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <memory>
#include <stdexcept>

#include "daemon/dds/topic_names.hpp"

namespace gravitas::daemon::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

// Enough unicast discovery ports for the daemon, `gravitas health`, the harness and tests on one
// host and domain (each participant id needs its own port pair).
constexpr std::uint32_t kMaxParticipantsPerHost = 32;

// Saturates at the 32-bit seconds of a DDS duration (68 years) instead of wrapping negative.
Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = std::clamp<std::int64_t>(
      ms.count(), 0, std::int64_t{std::numeric_limits<std::int32_t>::max()} * 1000);
  return Duration_t{static_cast<std::int32_t>(count / 1000),
                    static_cast<std::uint32_t>((count % 1000) * 1000000)};
}

Locator_t udpv4_locator(const std::string& address) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  if (!IPLocator::setIPv4(locator, address) || !IPLocator::isIPv4(address)) {
    throw std::invalid_argument("DDS network: '" + address +
                                "' is not an IPv4 address (use dotted form, e.g. 192.168.1.10)");
  }
  locator.port = 0;  // 0: the discovery ports of every participant id on that host
  return locator;
}

// "IPv4:port" of the discovery server with id `id` (its GUID prefix is derived from the id, as
// `fast-discovery-server -i <id>` and ROS_DISCOVERY_SERVER do).
eprosima::fastdds::rtps::RemoteServerAttributes discovery_server(const std::string& text, int id) {
  const auto colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoul(port) == 0 ||
      std::stoul(port) > 65535) {
    throw std::invalid_argument("DDS discovery server '" + text +
                                "': give IPv4:port, e.g. 127.0.0.1:11811");
  }
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  Locator_t locator = udpv4_locator(text.substr(0, colon));
  locator.port = static_cast<std::uint32_t>(std::stoul(port));
  server.metatrafficUnicastLocatorList.push_back(locator);
  if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(id, server.guidPrefix)) {
    throw std::invalid_argument("DDS discovery server '" + text + "': at most 256 servers");
  }
  return server;
}

// Fast DDS's builtin security plugins, configured by participant properties (the only place
// they are): PKI-DH authentication, access control by signed governance and permissions, AES-GCM
// encryption (the governance decides what is encrypted).
void set_security(fdds::DomainParticipantQos& qos, const SecuritySettings& security) {
  auto& properties = qos.properties().properties();
  // Fast DDS reads "file://" + path (here absolute, so three slashes).
  const auto file = [](const std::string& path) { return "file://" + path; };
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(security.identity_ca));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate",
                          file(security.certificate));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(security.private_key));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                          file(security.permissions_ca));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                          file(security.governance));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                          file(security.permissions));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// A 100 ms heartbeat lets a late-joining reader get TRANSIENT_LOCAL data promptly.
void set_fast_heartbeat(fdds::DataWriterQos& qos) {
  qos.reliable_writer_qos().times.heartbeatPeriod = Duration_t{0, 100000000};
}

// Sizes of strings and sequences vary: each sample gets the memory its serialized size needs.
// (Preallocation reserves the generated maximum, 100 elements per sequence and 255 characters per
// string, for every sample kept: about 140 kB per health instance, 280 MB for 2,000 joints.)
template <typename Qos>
void set_memory_policy(Qos& qos) {
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
}

// Explicit resource limits: `instances` keys of `per_instance` samples each (Fast DDS's defaults,
// 10 instances, refuse the 11th joint of a fleet).
template <typename Qos>
void set_limits(Qos& qos, std::uint32_t instances, std::int32_t per_instance) {
  auto& limits = qos.resource_limits();
  limits.max_instances = static_cast<std::int32_t>(instances);
  limits.max_samples_per_instance = per_instance;
  limits.max_samples = static_cast<std::int32_t>(instances) * per_instance;
  limits.allocated_samples = std::min(limits.allocated_samples, limits.max_samples);
}

// Queues of the KEEP_ALL command topics: a client's requests in flight, the daemon's requests
// waiting to be taken (the main loop takes them at every wake-up), a client's unread replies.
constexpr std::int32_t kRequestWriterQueue = 64;
constexpr std::int32_t kRequestReaderQueue = 256;
constexpr std::int32_t kReplyReaderQueue = 1024;

// Instances of a topic: one per joint (health) or device (results, progress); the command and
// diagnostics topics are keyless.
std::uint32_t instances(Channel channel, const FleetSize& fleet) {
  switch (channel) {
    case Channel::kHealth:
      return fleet.joints;
    case Channel::kCalibrationResult:
    case Channel::kActiveCalibration:
    case Channel::kProgress:
      return fleet.devices;
    default:
      return 1;
  }
}

template <typename Qos>
void set_channel_limits(Qos& qos, Channel channel, const FleetSize& fleet,
                        std::int32_t keep_all_queue) {
  set_limits(
      qos, instances(channel, fleet),
      qos.history().kind == fdds::KEEP_ALL_HISTORY_QOS ? keep_all_queue : qos.history().depth);
}

std::uint32_t round_up(std::size_t count) {
  constexpr std::size_t kMinimum = 16;
  constexpr std::size_t kMaximum = std::size_t{1} << 20;
  if (count > kMaximum) {
    throw std::invalid_argument("DDS: a fleet of " + std::to_string(count) +
                                " devices or joints is more than one daemon supports (" +
                                std::to_string(kMaximum) + ")");
  }
  return static_cast<std::uint32_t>(std::bit_ceil(std::max(count, kMinimum)));
}

}  // namespace

FleetSize fleet_capacity(std::size_t devices, std::size_t joints) {
  return FleetSize{round_up(devices), round_up(joints)};
}

const char* topic_name(Channel channel) {
  switch (channel) {
    case Channel::kHealth:
      return kHealthTopic;
    case Channel::kCalibrationResult:
      return kCalibrationResultTopic;
    case Channel::kActiveCalibration:
      return kActiveCalibrationTopic;
    case Channel::kProgress:
      return kProgressTopic;
    case Channel::kCommandRequest:
      return kCommandRequestTopic;
    case Channel::kCommandReply:
      return kCommandReplyTopic;
    case Channel::kDiagnostics:
      return kDiagnosticsTopic;
  }
  throw std::invalid_argument("unknown DDS channel");
}

const char* type_name(Channel channel) {
  switch (channel) {
    case Channel::kHealth:
      return "gravitas::msg::JointHealth";
    case Channel::kCalibrationResult:
      return "gravitas::msg::CalibrationResult";
    case Channel::kActiveCalibration:
      return "gravitas::msg::ActiveCalibration";
    case Channel::kProgress:
      return "gravitas::msg::Progress";
    case Channel::kCommandRequest:
      return "gravitas::msg::CommandRequest";
    case Channel::kCommandReply:
      return "gravitas::msg::CommandReply";
    case Channel::kDiagnostics:
      return "diagnostic_msgs::msg::dds_::DiagnosticArray_";
  }
  throw std::invalid_argument("unknown DDS channel");
}

fdds::DomainParticipantQos participant_qos(const NetworkSettings& network,
                                           const std::string& name) {
  fdds::DomainParticipantQos qos;
  qos.name(name);
  auto& builtin = qos.wire_protocol().builtin;
  // Announce often enough that a restarted daemon is found within a second or two.
  builtin.discovery_config.leaseDuration = Duration_t{10, 0};
  builtin.discovery_config.leaseDuration_announcementperiod = Duration_t{1, 0};

  for (const auto& peer : network.peers) {
    builtin.initialPeersList.push_back(udpv4_locator(peer));
  }
  // A client of the discovery servers: they relay discovery, no multicast or peer announcements.
  if (!network.discovery_servers.empty()) {
    builtin.discovery_config.discoveryProtocol =
        eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    for (std::size_t id = 0; id < network.discovery_servers.size(); ++id) {
      builtin.discovery_config.m_DiscoveryServers.push_back(
          discovery_server(network.discovery_servers[id], static_cast<int>(id)));
    }
  }

  if (network.localhost_only) {
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = kMaxParticipantsPerHost;
    qos.transport().user_transports.push_back(udp);

    const Locator_t loopback = udpv4_locator("127.0.0.1");
    builtin.initialPeersList.push_back(loopback);
    // Explicit unicast locators and no multicast ones: discovery and data stay on 127.0.0.1.
    builtin.metatrafficUnicastLocatorList.push_back(loopback);
    builtin.metatrafficMulticastLocatorList.clear();
    qos.wire_protocol().default_unicast_locator_list.push_back(loopback);
    qos.wire_protocol().default_multicast_locator_list.clear();
  } else if (!network.interfaces.empty()) {
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    for (const auto& address : network.interfaces) {
      (void)udpv4_locator(address);  // validates the address
      udp->interfaceWhiteList.push_back(address);
    }
    udp->maxInitialPeersRange = kMaxParticipantsPerHost;
    qos.transport().user_transports.push_back(udp);
  }
  if (network.security) {
    set_security(qos, *network.security);
  }
  return qos;
}

fdds::DataWriterQos writer_qos(Channel channel, const TopicSettings& settings) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  set_memory_policy(qos);
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  set_fast_heartbeat(qos);
  switch (channel) {
    case Channel::kHealth:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      if (settings.health_deadline.count() > 0) {
        qos.deadline().period = to_duration(settings.health_deadline);
      }
      // Asserted by the daemon's main loop, so a hung loop looks dead, not only a dead process.
      qos.liveliness().kind = fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      qos.liveliness().lease_duration = to_duration(settings.liveliness_lease);
      qos.liveliness().announcement_period = to_duration(settings.liveliness_lease / 3);
      break;
    case Channel::kCalibrationResult:
    case Channel::kActiveCalibration:
    case Channel::kDiagnostics:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
    case Channel::kProgress:
      qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      // Best effort and volatile: written samples go out at once; keeping more per device only
      // costs memory (64 per device was 280 MB with 1,000 devices).
      qos.history().depth = 4;
      break;
    case Channel::kCommandRequest:
      // Volatile: a restarted daemon must not re-run old requests.
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      break;
    case Channel::kCommandReply:
      // Discovery is asymmetric: the daemon's writer may learn of a client's reader after the
      // reply is written. Keeping the last replies lets that reader still get its own.
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().depth = 32;
      break;
  }
  set_channel_limits(qos, channel, settings.fleet, kRequestWriterQueue);
  return qos;
}

fdds::DataReaderQos reader_qos(Channel channel, const TopicSettings& settings) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  set_memory_policy(qos);
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  switch (channel) {
    case Channel::kHealth:
    case Channel::kCalibrationResult:
    case Channel::kActiveCalibration:
    case Channel::kDiagnostics:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      // Keep every instance's latest sample until it is taken, so a slow reader sees each cycle.
      qos.history().depth = 16;
      if (channel == Channel::kHealth) {
        // Fast DDS times a writer's liveliness with the reader's requested lease, so readers
        // request the daemon's (which must not exceed it for the two to match).
        qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
        qos.liveliness().lease_duration = to_duration(settings.liveliness_lease);
      }
      break;
    case Channel::kProgress:
      qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      qos.history().depth = 256;
      break;
    case Channel::kCommandRequest:
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      break;
    case Channel::kCommandReply:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      break;
  }
  set_channel_limits(qos, channel, settings.fleet,
                     channel == Channel::kCommandRequest ? kRequestReaderQueue : kReplyReaderQueue);
  return qos;
}

}  // namespace gravitas::daemon::dds
