// The installed unit passes `systemd-analyze verify` and scores an exposure <= 2.0 in
// `systemd-analyze security --offline=yes`; so does it with the real-time drop-in, which
// systemd then reads as allowing realtime scheduling.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/daemon/child_process.hpp"

namespace gravitas::test {
namespace {

const char* systemd_analyze() {
  for (const char* candidate : {"/usr/bin/systemd-analyze", "/bin/systemd-analyze"}) {
    if (::access(candidate, X_OK) == 0) {
      return candidate;
    }
  }
  return nullptr;
}

TEST(SystemdUnit, VerifyPasses) {
  const char* tool = systemd_analyze();
  if (tool == nullptr) {
    GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  }
  ASSERT_TRUE(std::filesystem::exists(GRAVITASD_PATH)) << "build gravitasd first";
  const auto [code, output] =
      // --man=no: Documentation=man:gravitasd(8) is installed by the package, not in the build.
      run_capture({tool, "verify", "--man=no", BUILD_TREE_UNIT_PATH}, std::chrono::seconds(60));
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(output.find("gravitas.service"), std::string::npos) << output;  // no complaints
}

TEST(SystemdUnit, SecurityExposureAtMostTwo) {
  const char* tool = systemd_analyze();
  if (tool == nullptr) {
    GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  }
  for (const char* unit : {INSTALLED_UNIT_PATH, BUILD_TREE_UNIT_PATH}) {
    const auto [code, output] = run_capture({tool, "security", "--offline=yes", "--no-pager", unit},
                                            std::chrono::seconds(60));
    ASSERT_EQ(code, 0) << output;
    std::smatch match;
    const std::regex overall(R"(Overall exposure level for gravitas\.service: ([0-9.]+))");
    ASSERT_TRUE(std::regex_search(output, match, overall)) << output;
    EXPECT_LE(std::stod(match[1].str()), 2.0) << output;
  }
}

TEST(SystemdUnit, DeclaresTheServiceContract) {
  std::ifstream file(INSTALLED_UNIT_PATH);
  std::stringstream text;
  text << file.rdbuf();
  for (const char* line :
       {"Type=notify", "WatchdogSec=", "Restart=on-failure", "StateDirectory=gravitas",
        "User=gravitas\n", "Group=gravitas\n", "UMask=0027\n", "StateDirectoryMode=0750\n",
        "ProtectSystem=strict", "NoNewPrivileges=yes", "PrivateTmp=yes", "PrivateDevices=yes",
        "ProtectKernelTunables=yes", "ProtectKernelModules=yes",
        "RestrictAddressFamilies=", "SystemCallFilter=", "MemoryDenyWriteExecute=yes",
        "RestrictRealtime=yes", "ExecStart=" GRAVITAS_INSTALL_BINDIR "/gravitasd "}) {
    EXPECT_NE(text.str().find(line), std::string::npos) << line;
  }
  // A dynamic user keeps its state under /var/lib/private (0700): the group could not read it.
  EXPECT_EQ(text.str().find("DynamicUser="), std::string::npos);
}

// The user the unit runs as is the one sysusers.d creates, with a group of the same name.
TEST(SystemdUnit, SysusersDeclaresTheServiceUser) {
  std::ifstream file(SYSUSERS_PATH);
  ASSERT_TRUE(file) << SYSUSERS_PATH;
  std::string line;
  int users = 0;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string type, name, id;
    fields >> type >> name >> id;
    EXPECT_EQ(type, "u") << line;
    EXPECT_EQ(name, "gravitas") << line;
    EXPECT_EQ(id, "-") << line;  // a system id chosen by systemd-sysusers, group of the same name
    ++users;
  }
  EXPECT_EQ(users, 1);
}

TEST(SystemdUnit, RealtimeDropInVerifiesAndAllowsRealtime) {
  const char* tool = systemd_analyze();
  if (tool == nullptr) {
    GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  }
  ASSERT_TRUE(std::filesystem::exists(GRAVITASD_PATH)) << "build gravitasd first";
  // systemd-analyze reads drop-ins from <unit's directory>/gravitas.service.d/.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gravitas-dropin-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "gravitas.service.d");
  std::filesystem::copy_file(BUILD_TREE_UNIT_PATH, dir / "gravitas.service",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(REALTIME_DROPIN_PATH, dir / "gravitas.service.d" / "realtime.conf",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string unit = (dir / "gravitas.service").string();
  const auto [code, output] =
      run_capture({tool, "verify", "--man=no", unit}, std::chrono::seconds(60));
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(output.find("realtime.conf"), std::string::npos) << output;  // no complaints
  const auto [security_code, report] = run_capture(
      {tool, "security", "--offline=yes", "--no-pager", unit}, std::chrono::seconds(60));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(security_code, 0) << report;
  EXPECT_NE(report.find("Service may acquire realtime scheduling"), std::string::npos) << report;
  std::smatch match;
  const std::regex overall(R"(Overall exposure level for gravitas\.service: ([0-9.]+))");
  ASSERT_TRUE(std::regex_search(report, match, overall)) << report;
  EXPECT_LE(std::stod(match[1].str()), 2.0) << report;
}

}  // namespace
}  // namespace gravitas::test
