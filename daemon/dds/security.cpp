#include "daemon/dds/security.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

namespace gravitas::daemon::dds {

namespace fs = std::filesystem;

namespace {

std::vector<std::pair<const char*, const std::string*>> files_of(const SecuritySettings& s) {
  return {{"identity_ca", &s.identity_ca}, {"certificate", &s.certificate},
          {"private_key", &s.private_key}, {"permissions_ca", &s.permissions_ca},
          {"governance", &s.governance},   {"permissions", &s.permissions}};
}

}  // namespace

void check_security_files(const SecuritySettings& security, const std::string& where) {
  for (const auto& [key, path] : files_of(security)) {
    const std::string name = where + key;
    if (path->empty()) {
      throw std::invalid_argument(name +
                                  ": missing (DDS security needs all six files: identity_ca, "
                                  "certificate, private_key, permissions_ca, governance, "
                                  "permissions)");
    }
    if (!fs::path(*path).is_absolute()) {
      throw std::invalid_argument(name + ": '" + *path + "' is not an absolute path");
    }
    std::error_code error;
    if (!fs::is_regular_file(*path, error)) {
      throw std::invalid_argument(name + ": file '" + *path +
                                  "' does not exist or is not a regular file");
    }
    if (::access(path->c_str(), R_OK) != 0) {
      throw std::invalid_argument(name + ": file '" + *path +
                                  "' is not readable by this user (check its permissions)");
    }
    // Whoever can read the key is this participant: like ssh, refuse a key others may read.
    const auto others = fs::perms::group_all | fs::perms::others_all;
    if (path == &security.private_key &&
        (fs::status(*path, error).permissions() & others) != fs::perms::none) {
      throw std::invalid_argument(name + ": file '" + *path +
                                  "' is accessible to group or others (chmod 600 it; only the "
                                  "participant's user may read its private key)");
    }
  }
}

SecuritySettings security_from_directory(const std::string& directory) {
  std::error_code error;
  const fs::path dir = fs::absolute(directory, error);
  if (error || !fs::is_directory(dir, error)) {
    throw std::invalid_argument("DDS security directory '" + directory +
                                "' does not exist (give the directory of one identity, with " +
                                kCertificateFile + ", " + kPrivateKeyFile + ", ...)");
  }
  SecuritySettings security;
  security.identity_ca = (dir / kIdentityCaFile).string();
  security.certificate = (dir / kCertificateFile).string();
  security.private_key = (dir / kPrivateKeyFile).string();
  security.permissions_ca = (dir / kPermissionsCaFile).string();
  security.governance = (dir / kGovernanceFile).string();
  security.permissions = (dir / kPermissionsFile).string();
  check_security_files(security, "DDS security directory " + dir.string() + ": ");
  return security;
}

}  // namespace gravitas::daemon::dds
