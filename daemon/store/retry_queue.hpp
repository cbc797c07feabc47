#pragma once
// Writes that wait while the store fails: a bounded FIFO of whole items (one item is one
// cycle's transaction), written oldest first, retried with exponential backoff after a
// transient StoreError. When the queue is full the oldest item is dropped and counted, so what
// could not be kept is never lost silently. A failure episode starts with the first failed
// write and ends with the first write that succeeds; drain() reports both edges once, so the
// owner logs an episode once. Single-threaded; time is passed in (testable without clocks).

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "daemon/store/store_error.hpp"

namespace gravitas::daemon::store {

struct RetryPolicy {
  std::size_t capacity = 64;  ///< whole items kept while failing; > 0
  std::chrono::milliseconds first_delay{1000};
  std::chrono::milliseconds max_delay{60000};
};

/// The current failure episode.
struct StoreTrouble {
  StoreFailure failure = StoreFailure::kOther;
  std::string message;  ///< the StoreError's text (file, operation, SQLite's words, hint)
  std::uint64_t attempts = 0;
  std::uint64_t dropped = 0;  ///< items dropped in this episode because the queue was full
};

/// What one drain() did; `started` and `ended` are true only on an episode's edges.
struct DrainReport {
  std::size_t written = 0;
  bool started = false;          ///< this drain's failure began an episode
  bool ended = false;            ///< this drain ended an episode (everything queued written)
  StoreTrouble ended_trouble{};  ///< the episode that ended, when `ended`
};

template <class Item>
class RetryQueue {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RetryQueue(RetryPolicy policy = {}) : policy_(policy) {
    if (policy_.capacity == 0 || policy_.first_delay.count() <= 0 ||
        policy_.max_delay < policy_.first_delay) {
      throw std::invalid_argument("retry queue: capacity and delays must be positive");
    }
  }

  /// Queues `item` behind the others; drops (and counts) the oldest when full. Returns
  /// whether one was dropped.
  bool push(Item item) {
    bool dropped = false;
    if (items_.size() == policy_.capacity) {
      items_.pop_front();
      ++dropped_total_;
      if (trouble_) {
        ++trouble_->dropped;
      }
      dropped = true;
    }
    items_.push_back(std::move(item));
    return dropped;
  }

  /// Writes queued items oldest first with `write(const Item&)` unless a retry is not yet due.
  /// A StoreError stops the drain (the item stays queued) and schedules the next attempt;
  /// transient or not, the item is kept: the owner decides what a lasting failure means.
  /// Any other exception drops the item that caused it and propagates.
  template <class Write>
  DrainReport drain(Clock::time_point now, Write&& write) {
    DrainReport report;
    if (trouble_ && now < next_attempt_) {
      return report;
    }
    while (!items_.empty()) {
      try {
        write(items_.front());
      } catch (const StoreError& e) {
        fail(now, e, report);
        return report;
      } catch (...) {
        items_.pop_front();
        throw;
      }
      items_.pop_front();
      ++report.written;
    }
    end(report);
    return report;
  }

  /// Runs one write that is not queued (opening the store, a re-baseline) under the same
  /// episode: a StoreError starts or continues it and propagates.
  template <class Write>
  DrainReport attempt(Clock::time_point now, Write&& write) {
    DrainReport report;
    try {
      write();
    } catch (const StoreError& e) {
      fail(now, e, report);
      throw;
    }
    return report;
  }

  [[nodiscard]] bool due(Clock::time_point now) const { return !trouble_ || now >= next_attempt_; }
  /// When the next retry is due; nullopt while the store works.
  [[nodiscard]] std::optional<Clock::time_point> next_attempt() const {
    return trouble_ ? std::optional<Clock::time_point>(next_attempt_) : std::nullopt;
  }
  [[nodiscard]] const std::optional<StoreTrouble>& trouble() const { return trouble_; }
  [[nodiscard]] std::size_t size() const { return items_.size(); }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] std::uint64_t dropped_total() const { return dropped_total_; }
  [[nodiscard]] const RetryPolicy& policy() const { return policy_; }

 private:
  void fail(Clock::time_point now, const StoreError& e, DrainReport& report) {
    if (!trouble_) {
      trouble_ = StoreTrouble{};
      report.started = true;
    }
    trouble_->failure = e.failure();
    trouble_->message = e.what();
    ++trouble_->attempts;
    // first_delay * 2^(attempts-1), capped; the shift is bounded so it cannot overflow.
    const auto doublings = std::min<std::uint64_t>(trouble_->attempts - 1, 20);
    const auto delay =
        std::min(policy_.max_delay, policy_.first_delay * (std::int64_t{1} << doublings));
    next_attempt_ = now < Clock::time_point::max() - delay ? now + delay : Clock::time_point::max();
  }

  void end(DrainReport& report) {
    if (trouble_) {
      report.ended = true;
      report.ended_trouble = std::move(*trouble_);
      trouble_.reset();
    }
  }

  RetryPolicy policy_;
  std::deque<Item> items_;
  std::optional<StoreTrouble> trouble_;
  Clock::time_point next_attempt_{};
  std::uint64_t dropped_total_ = 0;
};

}  // namespace gravitas::daemon::store
