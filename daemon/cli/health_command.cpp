#include "daemon/cli/health_command.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/cli/output_format.hpp"
#include "daemon/dds/health_view.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/dds/security.hpp"

namespace gravitas::daemon::cli {

namespace {

std::atomic<bool> stop_requested{false};

// Only sets the flag; the view polls it between waits (at most 200 ms apart).
extern "C" void request_stop(int /*signo*/) { stop_requested.store(true); }

struct HealthOptions {
  int domain = 0;
  bool domain_given = false;  ///< --domain; else $ROS_DOMAIN_ID, else 0
  bool follow = false;
  std::string format = "table";
  bool network = false;
  std::vector<std::string> devices;
  std::string level = "OK";
  std::string sort = "device";
  std::vector<std::string> discovery_servers;
  std::string security;  ///< directory of this user's DDS Security identity; empty: none
};

void run_health(const HealthOptions& options) {
  dds::HealthViewOptions view;
  view.domain_id = options.domain_given ? options.domain : dds::ros_domain_id().value_or(0);
  view.follow = options.follow;
  view.format = dds::parse_health_format(options.format);
  view.network.localhost_only = !options.network;
  view.network.discovery_servers = options.discovery_servers;
  if (!options.security.empty()) {
    view.network.security = dds::security_from_directory(options.security);
  }
  view.devices = options.devices;
  view.min_level = dds::parse_level(options.level);
  view.sort = options.sort == "level" ? dds::HealthSort::kLevel : dds::HealthSort::kDevice;
  view.format_time = iso_time;
  if (options.follow) {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
  }
  std::ostringstream err;
  const int code = dds::run_health_view(view, std::cout, err, stop_requested);
  if (code != 0) {
    std::string message = err.str();
    const std::string prefix = "gravitas health: ";
    if (message.rfind(prefix, 0) == 0) {
      message = message.substr(prefix.size());
    }
    while (!message.empty() && message.back() == '\n') {
      message.pop_back();
    }
    throw std::runtime_error(message);
  }
}

}  // namespace

void add_health_command(CLI::App& app) {
  auto options = std::make_shared<HealthOptions>();
  auto* command = app.add_subcommand(
      "health", "Live health of every device and joint, from gravitasd over DDS");
  auto* domain =
      command
          ->add_option("--domain", options->domain,
                       "DDS domain id of the daemon (0..232; default $ROS_DOMAIN_ID, else 0)")
          ->check(CLI::Range(0, 232));
  command->add_flag("--follow,-f", options->follow,
                    "keep printing every change, each with the time it was seen (and STALE once "
                    "when the daemon dies), until Ctrl-C; json prints one object per line");
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->add_flag("--network", options->network,
                    "also look beyond localhost (for a daemon with dds.localhost_only = false)");
  command->add_option("--device", options->devices,
                      "only this device (repeatable; a trailing * matches a prefix)");
  command->add_option("--level", options->level, "only joints at this level or worse")
      ->check(CLI::IsMember({"OK", "WARN", "ERROR", "STALE"}, CLI::ignore_case));
  command->add_option("--sort", options->sort, "device (then joint) or level (worst first)")
      ->check(CLI::IsMember({"device", "level"}));
  command->add_option("--discovery-server", options->discovery_servers,
                      "IPv4:port of a Fast DDS discovery server (repeatable; n-th is server id n)");
  command->add_option("--security", options->security,
                      "directory of a DDS Security identity (identity_ca.pem, cert.pem, key.pem, "
                      "permissions_ca.pem, governance.p7s, permissions.p7s) for a daemon with "
                      "[dds.security]");
  command->callback([options, domain] {
    options->domain_given = domain->count() > 0;
    run_health(*options);
  });
}

}  // namespace gravitas::daemon::cli
