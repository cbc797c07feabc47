#pragma once
// The main loop's gate in front of the command checks (dds/command_gate.hpp): per-client and
// unauthenticated rate limits over bounded per-client state. Dropped requests get no reply; a
// warning every 10 s at most says how many were dropped.

#include <cstdint>
#include <set>
#include <string>

#include "daemon/dds/command_gate.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::service {

class CommandAdmission {
 public:
  /// True when `request` is to be checked and answered; `token` is the configured one.
  [[nodiscard]] bool admit(const gravitas::msg::CommandRequest& request, const std::string& token);

 private:
  dds::CommandGate gate_;
  std::uint64_t dropped_ = 0;
  std::set<std::string> dropped_clients_;
  dds::CommandGate::Clock::time_point next_log_;
};

}  // namespace gravitas::daemon::service
