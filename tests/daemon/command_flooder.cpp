// A local participant that floods gravitasd's command topic, for the process tests: requests
// under `clients` different client ids with a wrong token, written as fast as Fast DDS takes them,
// until `duration_ms` have passed or SIGTERM. Prints how many it wrote on stderr.
//
//   command_flooder DOMAIN CLIENTS DURATION_MS

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "daemon/dds/participant.hpp"
#include "idl/gravitas.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_term(int /*signo*/) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  namespace gdds = gravitas::daemon::dds;
  if (argc != 4) {
    std::fprintf(stderr, "usage: command_flooder DOMAIN CLIENTS DURATION_MS\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const int clients = std::atoi(argv[2]);
  const auto duration = std::chrono::milliseconds(std::atol(argv[3]));
  if (clients < 1 || duration.count() < 1) {
    std::fprintf(stderr, "command_flooder: CLIENTS and DURATION_MS must be positive\n");
    return 2;
  }
  std::signal(SIGTERM, on_term);
  gdds::Participant participant(domain, gdds::NetworkSettings{}, "command-flooder");
  auto& writer = participant.create_writer(gdds::Channel::kCommandRequest, gdds::TopicSettings{});
  gravitas::msg::CommandRequest request;
  request.token("wrong");
  request.command("get_state");
  std::uint64_t written = 0;
  std::uint64_t refused = 0;
  const auto end = std::chrono::steady_clock::now() + duration;
  for (std::uint64_t i = 0; g_stop == 0 && std::chrono::steady_clock::now() < end; ++i) {
    request.client_id("flood-" + std::to_string(i % static_cast<std::uint64_t>(clients)));
    request.request_id(i + 1);
    if (writer.write(&request)) {
      ++written;
    } else {
      ++refused;  // its history is full of unacknowledged requests: the reader pushes back
    }
  }
  std::fprintf(stderr, "command_flooder: wrote %llu request(s), %llu refused by Fast DDS\n",
               static_cast<unsigned long long>(written), static_cast<unsigned long long>(refused));
  return 0;
}
