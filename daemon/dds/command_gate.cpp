#include "daemon/dds/command_gate.hpp"

#include <algorithm>
#include <stdexcept>

namespace gravitas::daemon::dds {

bool RateBucket::take(double rate, double burst, Clock::time_point now) {
  const double elapsed_s = std::chrono::duration<double>(now - refilled).count();
  if (elapsed_s > 0.0) {
    tokens = std::min(burst, tokens + elapsed_s * rate);
    refilled = now;
  }
  if (tokens < 1.0) {
    return false;
  }
  tokens -= 1.0;
  return true;
}

LineBudget::LineBudget(RateBucket::Clock::time_point now) {
  bucket_.tokens = kBurst;
  bucket_.refilled = now;
}

std::optional<std::uint64_t> LineBudget::take(RateBucket::Clock::time_point now) {
  if (!bucket_.take(kRatePerS, kBurst, now)) {
    ++suppressed_;
    return std::nullopt;
  }
  const auto suppressed = suppressed_;
  suppressed_ = 0;
  return suppressed;
}

CommandGate::CommandGate(CommandGateLimits limits) : limits_(limits) {
  if (limits_.max_clients == 0 || limits_.client_rate_per_s <= 0.0 || limits_.client_burst < 1.0 ||
      limits_.unauthenticated_rate_per_s <= 0.0 || limits_.unauthenticated_burst < 1.0) {
    throw std::invalid_argument(
        "command gate: max_clients must be > 0, rates > 0 and bursts >= 1 request");
  }
  unauthenticated_.tokens = limits_.unauthenticated_burst;
  unauthenticated_.refilled = Clock::now();
}

bool CommandGate::trusted(const std::string& client_id) const {
  const auto it = clients_.find(client_id);
  return it != clients_.end() && it->second.trusted;
}

void CommandGate::evict_oldest(std::list<std::string>& lru) {
  clients_.erase(lru.front());
  lru.pop_front();
}

void CommandGate::touch(Client& client, const std::string& client_id) {
  auto& from = client.trusted ? trusted_lru_ : untrusted_lru_;
  from.erase(client.lru);
  auto& to = client.trusted ? trusted_lru_ : untrusted_lru_;
  client.lru = to.insert(to.end(), client_id);
}

CommandGate::Client* CommandGate::find_or_add(const std::string& client_id, bool authenticated,
                                              Clock::time_point now) {
  if (auto it = clients_.find(client_id); it != clients_.end()) {
    return &it->second;
  }
  if (clients_.size() >= limits_.max_clients) {
    if (!untrusted_lru_.empty()) {
      evict_oldest(untrusted_lru_);  // untrusted clients go first, whoever arrives
    } else if (authenticated) {
      evict_oldest(trusted_lru_);  // only a trusted client displaces a trusted one
    } else {
      return nullptr;
    }
  }
  Client client;
  client.bucket.tokens = limits_.client_burst;
  client.bucket.refilled = now;
  client.trusted = false;
  client.lru = untrusted_lru_.insert(untrusted_lru_.end(), client_id);
  return &clients_.emplace(client_id, client).first->second;
}

Admission CommandGate::admit(const std::string& client_id, bool authenticated,
                             Clock::time_point now) {
  Client* client = find_or_add(client_id, authenticated, now);
  if (client != nullptr) {
    if (authenticated && !client->trusted) {
      untrusted_lru_.erase(client->lru);
      client->trusted = true;
      client->lru = trusted_lru_.insert(trusted_lru_.end(), client_id);
    } else {
      touch(*client, client_id);
    }
  }
  if (!authenticated && !unauthenticated_.take(limits_.unauthenticated_rate_per_s,
                                               limits_.unauthenticated_burst, now)) {
    return Admission::kUnauthenticatedRateLimit;
  }
  if (client != nullptr &&
      !client->bucket.take(limits_.client_rate_per_s, limits_.client_burst, now)) {
    return Admission::kClientRateLimit;
  }
  return Admission::kAdmit;
}

}  // namespace gravitas::daemon::dds
