#pragma once
// Admission of command requests before they are checked and answered, so that a local
// participant flooding the command topic cannot lock other clients out: every client has a rate
// limit (a token bucket), requests that fail the token check share one more, and the per-client
// state is bounded. A client becomes trusted by passing the token check; untrusted clients are
// evicted first and never evict a trusted one. A request that is not admitted is dropped without
// a reply (the daemon counts and logs the drops). Pure logic: the caller passes the time.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

namespace gravitas::daemon::dds {

struct CommandGateLimits {
  std::size_t max_clients = 256;  ///< per-client states kept (trusted and untrusted together)
  double client_rate_per_s = 20.0;
  double client_burst = 40.0;
  /// Shared by every request that fails the token check (they are answered "unauthorised").
  double unauthenticated_rate_per_s = 10.0;
  double unauthenticated_burst = 20.0;
};

/// A token bucket: `rate` tokens a second, at most `burst` saved up.
struct RateBucket {
  using Clock = std::chrono::steady_clock;
  double tokens = 0.0;
  Clock::time_point refilled;
  /// Takes one token after refilling at `rate` up to `burst`; false when none is left.
  bool take(double rate, double burst, Clock::time_point now);
};

/// How many log lines about single requests the daemon writes: at most `burst` at once and
/// `rate_per_s` after that; the rest are counted, and the count goes out with the next line.
class LineBudget {
 public:
  static constexpr double kRatePerS = 1.0;
  static constexpr double kBurst = 10.0;

  explicit LineBudget(RateBucket::Clock::time_point now = RateBucket::Clock::now());
  /// The number of lines suppressed since the last one written when this one may be written,
  /// nullopt when it is to be suppressed (and counted).
  [[nodiscard]] std::optional<std::uint64_t> take(RateBucket::Clock::time_point now);
  [[nodiscard]] std::uint64_t suppressed() const { return suppressed_; }
  /// The count of lines suppressed since the last one written, reset to 0 (for a final line).
  [[nodiscard]] std::uint64_t take_suppressed() { return std::exchange(suppressed_, 0); }

 private:
  RateBucket bucket_;
  std::uint64_t suppressed_ = 0;
};

enum class Admission {
  kAdmit,                     ///< check and answer it
  kClientRateLimit,           ///< this client's rate limit is exceeded: dropped
  kUnauthenticatedRateLimit,  ///< too many requests failing the token check: dropped
};

class CommandGate {
 public:
  using Clock = std::chrono::steady_clock;

  explicit CommandGate(CommandGateLimits limits = CommandGateLimits{});

  /// `authenticated`: the request carries the configured token (or none is configured).
  [[nodiscard]] Admission admit(const std::string& client_id, bool authenticated,
                                Clock::time_point now);

  [[nodiscard]] std::size_t clients() const { return clients_.size(); }
  [[nodiscard]] bool trusted(const std::string& client_id) const;
  [[nodiscard]] const CommandGateLimits& limits() const { return limits_; }

 private:
  using Bucket = RateBucket;
  struct Client {
    Bucket bucket;
    bool trusted = false;
    std::list<std::string>::iterator lru;  ///< in trusted_lru_ or untrusted_lru_
  };

  /// The client's state, created (evicting as the rules allow) when missing; null when the
  /// table is full of trusted clients and this one is not trusted.
  Client* find_or_add(const std::string& client_id, bool authenticated, Clock::time_point now);
  void touch(Client& client, const std::string& client_id);
  void evict_oldest(std::list<std::string>& lru);

  CommandGateLimits limits_;
  std::unordered_map<std::string, Client> clients_;
  std::list<std::string> trusted_lru_;    ///< least recently seen first
  std::list<std::string> untrusted_lru_;  ///< least recently seen first
  Bucket unauthenticated_;
};

}  // namespace gravitas::daemon::dds
