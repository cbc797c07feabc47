#include "daemon/harness/signature_measurement.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>
#include <thread>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/harness/scenario.hpp"
#include "diagnostics/features.hpp"
#include "plant/device_loader.hpp"

namespace gravitas::daemon::harness {
namespace {

using diagnostics::FeatureVector;
using diagnostics::kFeatureCount;

/// The kinds measured, each at its documented minimum detectable magnitude (documented_minimum,
/// scenario.hpp). Larger ones push some joints out of convergence (measured: motor_torque 0.1
/// on joint 1), which is a different symptom, handled by the self-test verdicts.
constexpr plant::FaultKind kProbes[] = {
    plant::FaultKind::kSensorGain,      plant::FaultKind::kSensorOffset,
    plant::FaultKind::kSensorNoise,     plant::FaultKind::kTendonSlack,
    plant::FaultKind::kTendonStiffness, plant::FaultKind::kTendonFriction,
    plant::FaultKind::kMotorTorque,
};

using Features = std::vector<FeatureVector>;  // one per joint

Features features_of(const estimator::CalibrationResult& r) {
  Features f;
  for (const auto& j : r.joints) f.push_back(diagnostics::extract_features(j));
  return f;
}

}  // namespace

std::vector<diagnostics::Signature> measure_signatures(const SignatureMeasurement& s) {
  const plant::DeviceModel device = plant::load_device(s.device);
  const int n = device.description.joint_count();
  struct Job {
    int probe = -1;  // -1: healthy
    int joint = 0;
    int seed_index = 0;
  };
  std::vector<Job> jobs;
  for (int i = 0; i < s.healthy_seeds; ++i) jobs.push_back({-1, 0, i});
  for (int p = 0; p < static_cast<int>(std::size(kProbes)); ++p) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < s.fault_seeds; ++i) jobs.push_back({p, j, i});
    }
  }
  std::vector<Features> results(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      try {
        const Job& job = jobs[k];
        std::vector<cycle::ActiveFault> faults;
        if (job.probe >= 0) {
          const plant::FaultKind kind = kProbes[static_cast<std::size_t>(job.probe)];
          faults.push_back({kind, job.joint, *documented_minimum(kind)});
        }
        // Fault runs reuse the healthy seeds so that the shift is not blurred by seed noise.
        const std::uint64_t seed = cycle::cycle_seed(s.seed, job.seed_index);
        results[k] = features_of(cycle::run_simulated_cycle(device, seed, faults, s.calibration));
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, s.jobs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // Healthy mean and spread of every (joint, feature).
  std::vector<std::array<double, kFeatureCount>> mean(static_cast<std::size_t>(n)),
      sd(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      double sum = 0, sum2 = 0, count = 0;
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (jobs[k].probe >= 0) continue;
        const double v = results[k][static_cast<std::size_t>(j)].value[f];
        if (!std::isfinite(v)) continue;
        sum += v;
        sum2 += v * v;
        count += 1;
      }
      const auto jj = static_cast<std::size_t>(j);
      mean[jj][f] = count > 0 ? sum / count : NAN;
      sd[jj][f] =
          count > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / count) / (count - 1))) : NAN;
    }
  }
  std::vector<diagnostics::Signature> table;
  for (int p = 0; p < static_cast<int>(std::size(kProbes)); ++p) {
    for (int fj = 0; fj < n; ++fj) {
      diagnostics::Signature sig;
      sig.kind = std::string(plant::to_string(kProbes[static_cast<std::size_t>(p)]));
      sig.joint = fj + 1;
      sig.shift.assign(static_cast<std::size_t>(n), {});
      for (int j = 0; j < n; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        for (std::size_t f = 0; f < kFeatureCount; ++f) {
          double sum = 0, count = 0;
          for (std::size_t k = 0; k < jobs.size(); ++k) {
            if (jobs[k].probe != p || jobs[k].joint != fj) continue;
            const double v = results[k][jj].value[f];
            if (!std::isfinite(v)) continue;
            sum += v;
            count += 1;
          }
          const double shift =
              count > 0 && sd[jj][f] > 0 ? (sum / count - mean[jj][f]) / sd[jj][f] : 0.0;
          sig.shift[jj][f] = std::isfinite(shift) ? shift : 0.0;
        }
      }
      table.push_back(std::move(sig));
    }
  }
  return table;
}

std::string signatures_as_cpp(const std::string& device,
                              const std::vector<diagnostics::Signature>& table,
                              const std::string& command) {
  std::ostringstream out;
  out << "// Measured on the simulated " << device << " with:\n//   " << command << "\n";
  out << "// Each row: kind, faulty joint, then per joint the standardised shift of every "
         "feature\n";
  out << "// (";
  for (std::size_t f = 0; f < kFeatureCount; ++f) {
    out << (f ? ", " : "") << diagnostics::to_string(static_cast<diagnostics::Feature>(f));
  }
  out << ").\n";
  char buf[64];
  for (const auto& sig : table) {
    out << "    {\"" << sig.kind << "\", " << sig.joint << ", {";
    for (std::size_t j = 0; j < sig.shift.size(); ++j) {
      out << (j ? ", " : "") << "{";
      for (std::size_t f = 0; f < kFeatureCount; ++f) {
        std::snprintf(buf, sizeof buf, "%s%.3g", f ? ", " : "", sig.shift[j][f]);
        out << buf;
      }
      out << "}";
    }
    out << "}},\n";
  }
  return out.str();
}

}  // namespace gravitas::daemon::harness
