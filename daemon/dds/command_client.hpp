#pragma once
// A client of the daemon's command interface (CLI, harness, tests): send a request, wait for the
// reply that carries its client id and request id.

#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "daemon/dds/participant.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

class CommandClient {
 public:
  /// `client_id` must be unique among the daemon's clients (e.g. name + pid).
  CommandClient(Participant& participant, std::string client_id);

  /// Waits (bounded by `timeout`) until the daemon's command reader has matched this client.
  bool wait_for_server(std::chrono::milliseconds timeout);

  /// Waits for the daemon, sends `command` for `device_id` and waits for its reply, all within
  /// `timeout`; nullopt on timeout (no daemon, or no reply). With several daemons on the domain,
  /// an "unknown device" refusal is returned only if no other daemon answers within 300 ms.
  std::optional<gravitas::msg::CommandReply> call(
      const std::string& command, const std::string& device_id,
      const std::map<std::string, std::string>& arguments, const std::string& token,
      std::chrono::milliseconds timeout);

 private:
  std::string client_id_;
  std::uint64_t next_request_id_ = 1;
  eprosima::fastdds::dds::DataWriter* requests_;
  SampleReader<gravitas::msg::CommandReply> replies_;
};

}  // namespace gravitas::daemon::dds
