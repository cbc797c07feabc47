#pragma once
// Where the daemon's DDS traffic may go. The default keeps everything on the loopback interface,
// like ROS 2's localhost-only mode; publishing on other interfaces is an explicit choice.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gravitas::daemon::dds {

/// DDS Security with Fast DDS's builtin plugins (PKI-DH authentication, Access-Permissions access
/// control, AES-GCM-GMAC encryption): the files of one participant's identity, all required,
/// absolute paths (security.hpp checks them; security_from_directory names them by convention).
struct SecuritySettings {
  std::string identity_ca;     ///< PEM certificate of the CA that signs every identity
  std::string certificate;     ///< this participant's PEM identity certificate (by identity_ca)
  std::string private_key;     ///< its PEM private key, unencrypted: readable by its user only
  std::string permissions_ca;  ///< PEM certificate of the CA that signs governance, permissions
  std::string governance;      ///< the domain's governance document, S/MIME signed
  std::string permissions;     ///< this identity's permissions document, S/MIME signed

  bool operator==(const SecuritySettings&) const = default;
};

struct NetworkSettings {
  /// true: UDPv4 on 127.0.0.1 only, builtin transports (shared memory, other interfaces) off,
  /// discovery by unicast to peers on 127.0.0.1, no multicast.
  /// false: also publish on the machine's other interfaces (multicast discovery as DDS does by
  /// default), restricted to `interfaces` when that is not empty.
  bool localhost_only = true;
  /// IPv4 addresses of the interfaces to use when localhost_only is false (empty: all).
  std::vector<std::string> interfaces;
  /// Extra unicast discovery peers (IPv4 addresses), e.g. hosts across a router.
  std::vector<std::string> peers;
  /// Fast DDS Discovery Servers as "IPv4:port", the n-th being server id n (ROS_DISCOVERY_SERVER
  /// order). Not empty: the participant is a client of these servers (no other discovery).
  std::vector<std::string> discovery_servers;
  /// Set: every participant must authenticate, and reads and writes only what its permissions
  /// grant; all traffic is encrypted. Unset: no DDS security (anyone on the reachable network
  /// can read and write the topics).
  std::optional<SecuritySettings> security;
};

/// How many keyed instances the endpoints of the keyed topics hold (their resource limits,
/// qos.cpp): one instance per device (calibration result, progress) or per joint (health).
/// Fast DDS's default, 10 instances, is too small for a fleet of more than 10 joints.
struct FleetSize {
  std::uint32_t devices = 1024;  ///< the default: what a client (CLI, harness) reads at most
  std::uint32_t joints = 8192;

  bool operator==(const FleetSize&) const = default;
};

/// Settings of the daemon's topics that depend on its schedule and fleet.
struct TopicSettings {
  /// Health samples are promised at least this often per instance (deadline QoS). Zero: none.
  std::chrono::milliseconds health_deadline{0};
  /// A writer not asserted for this long is considered dead by its readers (liveliness lease).
  std::chrono::milliseconds liveliness_lease{3000};
  /// > 0: rt/diagnostics goes out with health only when a level changes; the daemon republishes
  /// it this often. 0: with every health publication.
  std::chrono::milliseconds diagnostics_period{0};
  /// Instances the keyed endpoints hold; the daemon sizes it from its devices (fleet_capacity).
  FleetSize fleet;

  bool operator==(const TopicSettings&) const = default;
};

}  // namespace gravitas::daemon::dds
