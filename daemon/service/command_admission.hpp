#pragma once
// The main loop's gate in front of the command checks (dds/command_gate.hpp): per-client and
// unauthenticated rate limits over bounded per-client state. Dropped requests get no reply; a
// warning every 10 s at most says how many were dropped. Lines about single requests (refusals,
// get_state answers) are rate limited too (dds::LineBudget: 10 at once, then 1 a second), carry
// only escaped excerpts of what the sender chose, and say how many were left out.

#include <cstdint>
#include <set>
#include <string>

#include "daemon/dds/command_gate.hpp"
#include "daemon/service/log.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::service {

class CommandAdmission {
 public:
  /// True when `request` is to be checked and answered; `token` is the configured one.
  [[nodiscard]] bool admit(const gravitas::msg::CommandRequest& request, const std::string& token);

  /// Logs `line` (already made of excerpts) unless over the line budget; the first line after
  /// suppressed ones is preceded by their count.
  void log_request_line(Priority priority, const std::string& line);
  /// Logs the count of request lines left out since the last one written, if any (at stop).
  void log_suppressed_count();

 private:
  dds::CommandGate gate_;
  dds::LineBudget lines_;
  std::uint64_t dropped_ = 0;
  std::set<std::string> dropped_clients_;
  dds::CommandGate::Clock::time_point next_log_;
};

}  // namespace gravitas::daemon::service
