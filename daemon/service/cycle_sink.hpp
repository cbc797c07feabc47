#pragma once
// Where completed cycles go (the SQLite history). A cycle is handed over whole, once, from the
// service's main thread; the sink stores it in one transaction or throws.

#include <cstdint>
#include <vector>

#include "daemon/service/config.hpp"
#include "estimator/calibration_result.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::service {

struct CompletedCycle {
  const DeviceConfig* device = nullptr;
  std::uint64_t cycle = 0;      ///< 1-based per device and daemon run
  std::int64_t started_ns = 0;  ///< wall time, ns since the Unix epoch
  std::int64_t finished_ns = 0;
  const estimator::CalibrationResult* result = nullptr;
  const std::vector<gravitas::msg::JointHealth>* health = nullptr;
};

class CycleSink {
 public:
  virtual ~CycleSink() = default;
  CycleSink(const CycleSink&) = delete;
  CycleSink& operator=(const CycleSink&) = delete;

  /// Stores the cycle atomically (whole or not at all). Throws on failure.
  virtual void store(const CompletedCycle& cycle) = 0;

 protected:
  CycleSink() = default;
};

}  // namespace gravitas::daemon::service
