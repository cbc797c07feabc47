#pragma once
// Checks of the DDS Security files (network_settings.hpp: SecuritySettings) before Fast DDS sees
// them, so that a missing or unreadable file is named with the key that points at it; Fast DDS
// itself only says that the participant could not be created. qos.cpp turns the settings into
// the participant's properties.

#include <string>

#include "daemon/dds/network_settings.hpp"

namespace gravitas::daemon::dds {

/// The file names security_from_directory expects, as tests/daemon/security/make_pki.sh writes
/// them for each identity.
inline constexpr const char* kIdentityCaFile = "identity_ca.pem";
inline constexpr const char* kCertificateFile = "cert.pem";
inline constexpr const char* kPrivateKeyFile = "key.pem";
inline constexpr const char* kPermissionsCaFile = "permissions_ca.pem";
inline constexpr const char* kGovernanceFile = "governance.p7s";
inline constexpr const char* kPermissionsFile = "permissions.p7s";

/// The settings of the identity whose six files are in `directory` under the names above (made
/// absolute), checked with check_security_files. Throws std::invalid_argument naming a missing
/// file.
[[nodiscard]] SecuritySettings security_from_directory(const std::string& directory);

/// Throws std::invalid_argument, "<where><key>: file '<path>' ...", unless every path is
/// absolute and names a readable regular file, and the private key's mode grants nothing to
/// group or others. `where` prefixes the key names, e.g.
/// "config.toml: dds.security.".
void check_security_files(const SecuritySettings& security, const std::string& where);

}  // namespace gravitas::daemon::dds
