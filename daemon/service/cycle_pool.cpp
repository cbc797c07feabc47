#include "daemon/service/cycle_pool.hpp"

#include <poll.h>

#include <algorithm>
#include <functional>
#include <thread>

namespace gravitas::daemon::service {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

CyclePool::CyclePool(unsigned size)
    : size_(size > 0 ? size : std::max(1U, std::thread::hardware_concurrency())) {}

void CyclePool::start(std::string device_id, std::uint64_t cycle,
                      std::shared_ptr<CycleRunner> runner, ProgressFn progress, CycleKind kind) {
  Entry entry;
  entry.device_id = std::move(device_id);
  entry.runner = std::move(runner);
  entry.worker =
      std::make_unique<CycleWorker>(cycle, *entry.runner, std::move(progress), done_.fd(), kind);
  running_.push_back(std::move(entry));
}

bool CyclePool::request_stop(const std::string& device_id) {
  for (auto& entry : running_) {
    if (entry.device_id == device_id) {
      entry.worker->request_stop();
      return true;
    }
  }
  return false;
}

std::vector<FinishedCycle> CyclePool::take_finished() {
  done_.clear();
  std::vector<FinishedCycle> finished;
  const auto collect = [&](std::vector<Entry>& entries, bool abandoned) {
    for (auto it = entries.begin(); it != entries.end();) {
      if (!it->worker->finished()) {
        ++it;
        continue;
      }
      FinishedCycle done;
      done.device_id = it->device_id;
      done.cycle = it->worker->cycle();
      done.started_ns = it->worker->started_ns();
      done.started = it->worker->started();
      done.outcome = it->worker->take();
      done.abandoned = abandoned;
      finished.push_back(std::move(done));
      it = entries.erase(it);
    }
  };
  collect(running_, false);
  collect(abandoned_, true);
  return finished;
}

std::vector<OverdueCycle> CyclePool::abandon_overdue(Clock::time_point now,
                                                     std::chrono::milliseconds timeout) {
  std::vector<OverdueCycle> overdue;
  if (timeout.count() <= 0) {
    return overdue;
  }
  for (auto it = running_.begin(); it != running_.end();) {
    const auto ran = now - it->worker->started();
    if (ran < timeout) {
      ++it;
      continue;
    }
    it->worker->request_stop();
    overdue.push_back(OverdueCycle{it->device_id, it->worker->cycle(),
                                   std::chrono::duration_cast<std::chrono::milliseconds>(ran)});
    abandoned_.push_back(std::move(*it));
    it = running_.erase(it);
  }
  return overdue;
}

std::optional<CyclePool::Clock::time_point> CyclePool::next_timeout(
    std::chrono::milliseconds timeout) const {
  std::optional<Clock::time_point> next;
  if (timeout.count() <= 0) {
    return next;
  }
  for (const auto& entry : running_) {
    const auto at = entry.worker->started() + timeout;
    next = next ? std::min(*next, at) : at;
  }
  return next;
}

bool CyclePool::stop_all(Clock::time_point deadline, std::vector<FinishedCycle>& ended) {
  for (auto* entries : {&running_, &abandoned_}) {
    for (auto& entry : *entries) {
      entry.worker->request_stop();
    }
  }
  while (true) {
    for (auto& done : take_finished()) {
      ended.push_back(std::move(done));
    }
    if (idle()) {
      return true;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      return false;
    }
    pollfd fd{done_.fd(), POLLIN, 0};
    ::poll(&fd, 1, static_cast<int>(left));
  }
}

std::chrono::milliseconds jittered_interval(std::chrono::milliseconds interval, double jitter,
                                            const std::string& device_id, std::uint64_t cycle) {
  if (interval.count() <= 0 || jitter <= 0.0) {
    return interval;
  }
  const std::uint64_t bits = splitmix64(std::hash<std::string>{}(device_id) ^ splitmix64(cycle));
  // Uniform in [-1, 1).
  const double u = static_cast<double>(bits >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  const auto shift = static_cast<std::int64_t>(u * jitter * static_cast<double>(interval.count()));
  return std::chrono::milliseconds(std::max<std::int64_t>(0, interval.count() + shift));
}

}  // namespace gravitas::daemon::service
