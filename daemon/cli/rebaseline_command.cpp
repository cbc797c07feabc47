#include "daemon/cli/rebaseline_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/daemon_command.hpp"
#include "daemon/dds/command.hpp"
#include "daemon/dds/command_client.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/dds/security.hpp"

namespace gravitas::daemon::cli {

namespace {

struct RebaselineOptions {
  std::string device;
  int joint = 0;  ///< 0: every joint
  std::string reason;
  int domain = 0;
  bool domain_given = false;  ///< --domain; else $ROS_DOMAIN_ID, else 0
  bool network = false;
  std::vector<std::string> discovery_servers;
  std::string security;  ///< directory of this user's DDS Security identity; empty: none
  std::string token;
  double timeout_s = 5.0;
};

void run_rebaseline(const RebaselineOptions& options) {
  dds::NetworkSettings network;
  network.localhost_only = !options.network;
  network.discovery_servers = options.discovery_servers;
  if (!options.security.empty()) {
    network.security = dds::security_from_directory(options.security);
  }
  const int domain = options.domain_given ? options.domain : dds::ros_domain_id().value_or(0);
  dds::Participant participant(domain, network, "gravitas-rebaseline");
  dds::CommandClient client(participant, "gravitas-rebaseline-" + std::to_string(::getpid()));
  std::map<std::string, std::string> arguments;
  if (options.joint > 0) {
    arguments["joint"] = std::to_string(options.joint);
  }
  if (!options.reason.empty()) {
    arguments["reason"] = options.reason;
  }
  const auto timeout = std::chrono::milliseconds(std::lround(options.timeout_s * 1000.0));
  const auto reply = client.call("rebaseline", options.device, arguments, options.token, timeout);
  // The exit statuses of `gravitas daemon`: 5 when no daemon answered, 4 when it refused.
  if (!reply) {
    std::cerr << "gravitas: error: no gravitasd answered on DDS domain " << domain << " within "
              << options.timeout_s
              << " s (is it running? same --domain, --network, --discovery-server, --security?)\n";
    throw ExitStatus{kExitNoDaemon};
  }
  if (!reply->accepted()) {
    std::cerr << "gravitas: error: rebaseline refused by gravitasd: " << reply->reason() << '\n';
    throw ExitStatus{kExitRefused};
  }
  std::cout << reply->reason() << '\n';
}

}  // namespace

void add_rebaseline_command(CLI::App& app) {
  auto options = std::make_shared<RebaselineOptions>();
  auto* command = app.add_subcommand(
      "rebaseline",
      "Tell gravitasd a device (or joint) was repaired or had a part swapped: its open fault "
      "events close with the reason and its diagnostics start a new baseline");
  command->add_option("DEVICE", options->device, "the repaired device's id")->required();
  command->add_option("--joint", options->joint, "only this joint (1-based; default every joint)")
      ->check(CLI::Range(1, 1024));
  command
      ->add_option("--reason", options->reason,
                   "what was done, e.g. \"sensor replaced\" (one line, at most " +
                       std::to_string(dds::kMaxRebaselineReason) + " bytes)")
      ->check([](const std::string& text) { return dds::rebaseline_reason_error(text); });
  auto* domain =
      command
          ->add_option("--domain", options->domain,
                       "DDS domain id of the daemon (0..232; default $ROS_DOMAIN_ID, else 0)")
          ->check(CLI::Range(0, 232));
  command
      ->add_option("--token", options->token,
                   "the daemon's [commands] token, if it has one (default $GRAVITAS_COMMAND_TOKEN)")
      ->envname("GRAVITAS_COMMAND_TOKEN");
  command
      ->add_option("--timeout", options->timeout_s,
                   "seconds to wait for the daemon's reply (default 5)")
      ->check(CLI::Range(0.1, 600.0));
  command->add_flag("--network", options->network,
                    "also look beyond localhost (for a daemon with dds.localhost_only = false)");
  command->add_option("--discovery-server", options->discovery_servers,
                      "IPv4:port of a Fast DDS discovery server (repeatable; n-th is server id n)");
  command->add_option("--security", options->security,
                      "directory of a DDS Security identity (identity_ca.pem, cert.pem, key.pem, "
                      "permissions_ca.pem, governance.p7s, permissions.p7s) for a daemon with "
                      "[dds.security]");
  command->callback([options, domain] {
    options->domain_given = domain->count() > 0;
    run_rebaseline(*options);
  });
}

}  // namespace gravitas::daemon::cli
