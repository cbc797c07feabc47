// gravitasd in DDS Security mode, with a PKI made at test time by make_pki.sh: an authenticated
// monitor reads health; a participant without an identity reads nothing and its commands are
// neither answered nor acted on; the monitor has no permission to send commands; the operator's
// commands work without any token.

#include <sys/stat.h>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/dds/security.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

class SecureGravitasdTest : public GravitasdTest {
 protected:
  void SetUp() override {
    GravitasdTest::SetUp();
    const auto [code, output] = run_capture({MAKE_PKI_PATH, path("pki")}, milliseconds(60000));
    ASSERT_EQ(code, 0) << output;
  }

  gdds::NetworkSettings identity(const std::string& who) const {
    gdds::NetworkSettings network;
    network.security = gdds::security_from_directory(path("pki/" + who));
    return network;
  }

  std::string secure_config(const std::string& name) const {
    const auto file = [&](const char* f) { return "\"" + path("pki/daemon/") + f + "\"\n"; };
    return one_synthetic_device(
        name, "20ms",
        "[dds.security]\nidentity_ca = " + file("identity_ca.pem") +
            "certificate = " + file("cert.pem") + "private_key = " + file("key.pem") +
            "permissions_ca = " + file("permissions_ca.pem") +
            "governance = " + file("governance.p7s") + "permissions = " + file("permissions.p7s"));
  }
};

bool two_joints(const std::vector<gravitas::msg::JointHealth>& all) {
  return keys_of(all).size() == 2;
}

TEST_F(SecureGravitasdTest, OnlyPermittedIdentitiesReadHealthAndSendCommands) {
  constexpr int kDomain = 143;
  auto daemon =
      start({"--config", secure_config("secure.toml"), "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(wait_for_log(*daemon, "hand-1 cycle 1:", milliseconds(20000)))
      << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("DDS security on"), std::string::npos)
      << daemon->stderr_text();
  // DDS security is the authority: no "only get_state" notice although no token is set.
  EXPECT_EQ(daemon->stderr_text().find("only get_state is answered"), std::string::npos);

  // The monitor authenticates and reads health.
  gdds::Participant monitor(kDomain, identity("monitor"), "test-monitor");
  gdds::SampleReader<gravitas::msg::JointHealth> monitor_health(monitor, gdds::Channel::kHealth);
  const auto seen = collect(monitor_health, two_joints, milliseconds(20000));
  EXPECT_TRUE(two_joints(seen)) << seen.size() << " sample(s)\n" << daemon->stderr_text();

  // A participant without an identity is not let in: no health, no reply, nothing done.
  {
    gdds::Participant stranger(kDomain, gdds::NetworkSettings{}, "test-stranger");
    gdds::SampleReader<gravitas::msg::JointHealth> health(stranger, gdds::Channel::kHealth);
    gdds::CommandClient client(stranger, "stranger-" + std::to_string(::getpid()));
    EXPECT_FALSE(client.wait_for_server(milliseconds(3000)));
    EXPECT_FALSE(client.call("calibrate", "hand-1", {}, "", milliseconds(2000)).has_value());
    EXPECT_TRUE(health.take().empty());
  }

  // The monitor's permissions do not grant publishing on the command topic: Fast DDS refuses
  // to create the writer, so no request of the monitor's can reach the daemon.
  try {
    gdds::CommandClient client(monitor, "monitor-" + std::to_string(::getpid()));
    ADD_FAILURE() << "the monitor could create a command writer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("permissions do not grant publishing"), std::string::npos)
        << e.what();
  }
  // Nothing of theirs ran: still the first cycle, no command logged.
  EXPECT_EQ(daemon->stderr_text().find("hand-1 cycle 2:"), std::string::npos)
      << daemon->stderr_text();
  EXPECT_EQ(daemon->stderr_text().find("command '"), std::string::npos) << daemon->stderr_text();

  // The operator's commands are answered and acted on, with no token.
  gdds::Participant operator_participant(kDomain, identity("operator"), "test-operator");
  gdds::CommandClient client(operator_participant, "operator-" + std::to_string(::getpid()));
  ASSERT_TRUE(client.wait_for_server(milliseconds(20000))) << daemon->stderr_text();
  const auto reply = client.call("calibrate", "hand-1", {}, "", milliseconds(10000));
  ASSERT_TRUE(reply) << daemon->stderr_text();
  EXPECT_TRUE(reply->accepted()) << reply->reason();
  EXPECT_TRUE(wait_for_log(*daemon, "hand-1 cycle 2:")) << daemon->stderr_text();

  // The CLI: health as the monitor, rebaseline as the operator; not rebaseline as the monitor.
  const std::string domain = std::to_string(kDomain);
  const auto [health_code, health_output] =
      run_capture({gravitas_cli_path(), "health", "--domain", domain, "--security",
                   path("pki/monitor"), "--format", "json"},
                  milliseconds(30000));
  EXPECT_EQ(health_code, 0) << health_output;
  EXPECT_NE(health_output.find("\"hand-1\""), std::string::npos) << health_output;
  const auto [refused_code, refused_output] =
      run_capture({gravitas_cli_path(), "rebaseline", "hand-1", "--domain", domain, "--security",
                   path("pki/monitor")},
                  milliseconds(30000));
  EXPECT_EQ(refused_code, 1) << refused_output;
  EXPECT_NE(refused_output.find("permissions do not grant publishing"), std::string::npos)
      << refused_output;
  const auto [rebaseline_code, rebaseline_output] =
      run_capture({gravitas_cli_path(), "rebaseline", "hand-1", "--domain", domain, "--security",
                   path("pki/operator"), "--reason", "secure test", "--timeout", "20"},
                  milliseconds(30000));
  EXPECT_EQ(rebaseline_code, 0) << rebaseline_output << daemon->stderr_text();

  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(milliseconds(5000)), 0) << daemon->stderr_text();
}

TEST_F(SecureGravitasdTest, MissingSecurityFilesAreNamedAtStart) {
  std::string config = secure_config("missing.toml");
  const std::string key = path("pki/daemon/key.pem");
  ASSERT_EQ(::unlink(key.c_str()), 0);
  auto daemon = start({"--config", config, "--domain", "144"});
  EXPECT_EQ(daemon->wait(milliseconds(10000)), 2) << daemon->stderr_text();
  EXPECT_NE(
      daemon->stderr_text().find("dds.security.private_key: file '" + key + "' does not exist"),
      std::string::npos)
      << daemon->stderr_text();
}

}  // namespace
}  // namespace gravitas::test
