#include "daemon/service/command_admission.hpp"

#include "daemon/dds/command.hpp"

namespace gravitas::daemon::service {

namespace {

// Client ids are the sender's choice: log a bounded prefix and count at most this many.
constexpr std::size_t kClientIdLogged = 64;
constexpr std::size_t kClientsCounted = 1024;

}  // namespace

bool CommandAdmission::admit(const gravitas::msg::CommandRequest& request,
                             const std::string& token) {
  const bool authenticated = token.empty() || dds::token_matches(request.token(), token);
  const auto now = dds::CommandGate::Clock::now();
  const auto admission = gate_.admit(request.client_id(), authenticated, now);
  if (admission == dds::Admission::kAdmit) {
    return true;
  }
  ++dropped_;
  if (dropped_clients_.size() < kClientsCounted) {
    dropped_clients_.insert(dds::excerpt(request.client_id(), kClientIdLogged));
  }
  if (now >= next_log_) {
    log(Priority::kWarning,
        "commands: dropped " + std::to_string(dropped_) + " request(s) of " +
            std::to_string(dropped_clients_.size()) + " client(s) over the " +
            (admission == dds::Admission::kClientRateLimit ? "per-client" : "unauthenticated") +
            " rate limit; no reply sent");
    dropped_ = 0;
    dropped_clients_.clear();
    next_log_ = now + std::chrono::seconds(10);
  }
  return false;
}

namespace {

void log_not_logged(std::uint64_t count) {
  if (count > 0) {
    log(Priority::kNotice,
        "commands: " + std::to_string(count) + " request line(s) not logged (over " +
            std::to_string(static_cast<int>(dds::LineBudget::kRatePerS)) + " line(s) a second)");
  }
}

}  // namespace

void CommandAdmission::log_request_line(Priority priority, const std::string& line) {
  const auto suppressed = lines_.take(dds::CommandGate::Clock::now());
  if (!suppressed) {
    return;
  }
  log_not_logged(*suppressed);
  log(priority, line);
}

void CommandAdmission::log_suppressed_count() { log_not_logged(lines_.take_suppressed()); }

}  // namespace gravitas::daemon::service
