#include "daemon/cli/daemon_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/cli/cli_common.hpp"
#include "daemon/dds/command.hpp"
#include "daemon/dds/command_client.hpp"
#include "daemon/dds/health_view.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/dds/security.hpp"

namespace gravitas::daemon::cli {

namespace {

/// One option of a verb: its value goes into the request's arguments under `key` (left out when
/// not given). A name without a leading dash is a positional argument.
struct VerbOption {
  const char* name;
  const char* key;
  const char* help;
  bool required = false;
  std::optional<CLI::Validator> check = std::nullopt;
};

/// A `gravitas daemon` verb: the DDS command it sends and the arguments it carries. Adding a
/// verb is one entry in kVerbs (and, for a new DDS command, its kind in daemon/dds/command.cpp).
struct Verb {
  const char* name;
  const char* command;  ///< the DDS command (daemon/dds/command.hpp)
  const char* help;
  bool device_required = true;  ///< false: DEVICE may be left out (every device)
  std::vector<VerbOption> options;
};

CLI::Validator printable_line() {
  return CLI::Validator([](const std::string& text) { return dds::rebaseline_reason_error(text); },
                        "TEXT");
}

const std::vector<Verb>& verbs() {
  static const std::vector<Verb> table{
      {"calibrate", "calibrate", "Run a full calibration of DEVICE now", true, {}},
      {"check",
       "check",
       "Run a quick check of DEVICE now (a full calibration when it has none)",
       true,
       {}},
      {"rebaseline",
       "rebaseline",
       "DEVICE (or one joint) was repaired: close its open fault events with the reason and start "
       "a new baseline (same as `gravitas rebaseline`)",
       true,
       {{"--joint", "joint", "only this joint (1-based; default every joint)", false,
         CLI::Range(1, 1024)},
        {"--reason", "reason",
         "what was done, e.g. \"sensor replaced\" (one line of printable text)", true,
         printable_line()}}},
      {"inject",
       "inject_fault",
       "Inject a fault into DEVICE's simulated plant from its next cycle (gravitasd --test-mode "
       "only)",
       true,
       {{"KIND", "kind", "the plant fault (docs/PLANT.md)", true},
        {"--joint", "joint", "the faulty joint (1-based)", true, CLI::Range(1, 1024)},
        {"--magnitude", "magnitude", "the fault's size, in the kind's unit (docs/PLANT.md)", false,
         CLI::Number},
        {"--profile", "profile", "step (default) or ramp", false, CLI::IsMember({"step", "ramp"})},
        {"--onset", "onset_s", "simulated seconds into the cycle before it starts (default 0)",
         false, CLI::NonNegativeNumber},
        {"--ramp", "ramp_s", "seconds of a ramp to the full magnitude", false,
         CLI::PositiveNumber}}},
      {"clear",
       "clear_faults",
       "Remove every injected fault of DEVICE (gravitasd --test-mode only)",
       true,
       {}},
      {"state", "get_state", "The daemon's latest health of DEVICE, or of every device", false, {}},
      {"rollback",
       "rollback",
       "Give DEVICE an earlier calibration version again (the one before the version in effect, "
       "or --version): handed to its driver, recorded, published on gravitas/active_calibration",
       true,
       {{"--version", "version", "the version to restore (default: the one before the active one)",
         false, CLI::PositiveNumber},
        {"--reason", "reason", "why, e.g. \"gain drifted after the update\" (one line)", false,
         printable_line()}}},
      {"abort",
       "abort",
       "Stop the running cycle of DEVICE (of every device when left out) now: every joint braked, "
       "the calibration recorded as interrupted",
       false,
       {}},
  };
  return table;
}

/// How to reach the daemon, shared by every verb.
struct Connection {
  int domain = 0;
  CLI::Option* domain_option = nullptr;  ///< given: --domain; else $ROS_DOMAIN_ID, else 0
  bool network = false;
  std::vector<std::string> discovery_servers;
  std::string security;  ///< directory of this user's DDS Security identity; empty: none
  std::string token;
  double timeout_s = 5.0;
  std::string format = "text";
};

struct Request {
  std::string device;
  std::map<std::string, std::string> given;  ///< by argument key; empty: not given
};

nlohmann::json reply_json(const Verb& verb, const Request& request,
                          const gravitas::msg::CommandReply& reply) {
  nlohmann::json out{
      {"verb", verb.name},
      {"command", verb.command},
      {"device", request.device.empty() ? nlohmann::json() : nlohmann::json(request.device)},
      {"accepted", reply.accepted()},
      {"reason", reply.reason()}};
  if (std::string(verb.command) == dds::command_name(dds::CommandKind::kGetState)) {
    auto& state = out["state"] = nlohmann::json::array();
    for (const auto& joint : reply.state()) {
      state.push_back(nlohmann::json::parse(dds::health_json(joint)));
    }
  }
  return out;
}

void run_verb(const Verb& verb, const Connection& connection, const Request& request) {
  dds::NetworkSettings network;
  network.localhost_only = !connection.network;
  network.discovery_servers = connection.discovery_servers;
  if (!connection.security.empty()) {
    network.security = dds::security_from_directory(connection.security);
  }
  const int domain =
      connection.domain_option->count() > 0 ? connection.domain : dds::ros_domain_id().value_or(0);
  dds::Participant participant(domain, network, "gravitas-daemon");
  dds::CommandClient client(participant, "gravitas-daemon-" + std::to_string(::getpid()));
  std::map<std::string, std::string> arguments;
  for (const auto& [key, value] : request.given) {
    if (!value.empty()) {
      arguments[key] = value;
    }
  }
  const auto timeout = std::chrono::milliseconds(std::lround(connection.timeout_s * 1000.0));
  const auto reply =
      client.call(verb.command, request.device, arguments, connection.token, timeout);
  if (!reply) {
    std::cerr << "gravitas: error: no gravitasd answered on DDS domain " << domain << " within "
              << connection.timeout_s
              << " s (is it running? same --domain, --network, --discovery-server, --security?)\n";
    throw ExitStatus{kExitNoDaemon};
  }
  if (connection.format == "json") {
    std::cout << reply_json(verb, request, *reply).dump() << '\n';
  } else if (reply->accepted() && !reply->state().empty()) {
    const std::vector<gravitas::msg::JointHealth> state(reply->state().begin(),
                                                        reply->state().end());
    std::cout << dds::health_table(state);
  } else if (reply->accepted()) {
    std::cout << reply->reason() << '\n';
  }
  if (!reply->accepted()) {
    std::cout.flush();
    std::cerr << "gravitas: error: " << verb.name << " refused by gravitasd: " << reply->reason()
              << '\n';
    throw ExitStatus{kExitRefused};
  }
}

void add_connection_options(CLI::App& command, Connection& connection) {
  connection.domain_option =
      command
          .add_option("--domain", connection.domain,
                      "DDS domain id of the daemon (0..232; default $ROS_DOMAIN_ID, else 0)")
          ->check(CLI::Range(0, 232));
  command
      .add_option("--token", connection.token,
                  "the daemon's [commands] token, if it has one (better: $GRAVITAS_COMMAND_TOKEN, "
                  "which `ps` does not show)")
      ->envname("GRAVITAS_COMMAND_TOKEN");
  command
      .add_option("--timeout", connection.timeout_s,
                  "seconds to wait for the daemon's reply (default 5)")
      ->check(CLI::Range(0.1, 600.0));
  command
      .add_option("--format", connection.format, "text (default) or json (one object on one line)")
      ->check(CLI::IsMember({"text", "json"}));
  command.add_flag("--network", connection.network,
                   "also look beyond localhost (for a daemon with dds.localhost_only = false)");
  command.add_option("--discovery-server", connection.discovery_servers,
                     "IPv4:port of a Fast DDS discovery server (repeatable; n-th is server id n)");
  command.add_option("--security", connection.security,
                     "directory of a DDS Security identity (identity_ca.pem, cert.pem, key.pem, "
                     "permissions_ca.pem, governance.p7s, permissions.p7s) for a daemon with "
                     "[dds.security]");
}

}  // namespace

void add_daemon_command(CLI::App& app) {
  auto* daemon = app.add_subcommand(
      "daemon",
      "Drive a running gravitasd over DDS: calibrate, check, rebaseline, inject, clear, state");
  daemon->require_subcommand(1);
  for (const auto& verb : verbs()) {
    auto connection = std::make_shared<Connection>();
    auto request = std::make_shared<Request>();
    auto* command = daemon->add_subcommand(verb.name, verb.help);
    auto* device = command->add_option(
        "DEVICE", request->device,
        verb.device_required ? "the device's id" : "the device's id (default every device)");
    if (verb.device_required) {
      device->required();
    }
    for (const auto& option : verb.options) {
      const std::string key = option.key;
      auto* added = command->add_option(option.name, request->given[key], option.help);
      if (key == "kind") {
        added->check(CLI::IsMember(dds::fault_kind_names()));
      }
      if (option.required) {
        added->required();
      }
      if (option.check) {
        added->check(*option.check);
      }
    }
    add_connection_options(*command, *connection);
    command->callback([&verb, connection, request] { run_verb(verb, *connection, *request); });
  }
}

}  // namespace gravitas::daemon::cli
