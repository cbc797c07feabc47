#include "daemon/harness/signature_measurement.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <sstream>
#include <thread>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/harness/scenario.hpp"
#include "plant/device_loader.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon::harness {
namespace {

using diagnostics::FeatureVector;
using diagnostics::kFeatureCount;

/// The kinds measured, each at multiples of its documented minimum detectable magnitude
/// (documented_minimum, scenario.hpp): a fault's pattern need not scale linearly (a tendon that
/// loses most of its stiffness moves the backlash probe the other way than one that loses half),
/// so each multiple gives a signature row of its own. Much larger faults push joints out of
/// convergence (measured: motor_torque 0.1 on joint 1), a different symptom that the self-test
/// verdicts handle.
constexpr plant::FaultKind kProbes[] = {
    plant::FaultKind::kSensorGain,      plant::FaultKind::kSensorOffset,
    plant::FaultKind::kSensorNoise,     plant::FaultKind::kTendonSlack,
    plant::FaultKind::kTendonStiffness, plant::FaultKind::kTendonFriction,
    plant::FaultKind::kMotorTorque,
};

using Features = std::vector<FeatureVector>;  // one per joint
using Row = std::array<double, kFeatureCount>;

Features features_of(const estimator::CalibrationResult& r) {
  Features f;
  for (const auto& j : r.joints) f.push_back(diagnostics::extract_features(j));
  return f;
}

double probe_magnitude(plant::FaultKind kind, double multiple) {
  return largest_plausible_magnitude(kind, *documented_minimum(kind) * multiple);
}

/// The C++ spelling of `kind` in the generated tables: "sensor_gain" is
/// plant::FaultKind::kSensorGain (the enumerators are the snake_case names in CamelCase).
std::string enumerator(plant::FaultKind kind) {
  std::string out = "plant::FaultKind::k";
  bool upper = true;
  for (const char c : plant::to_string(kind)) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

double digamma(double x) {
  double r = 0.0;
  for (; x < 8.0; x += 1.0) r -= 1.0 / x;
  const double f = 1.0 / (x * x);
  return r + std::log(x) - 0.5 / x - f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252)));
}

double trigamma(double x) {
  double r = 0.0;
  for (; x < 8.0; x += 1.0) r += 1.0 / (x * x);
  const double f = 1.0 / (x * x);
  return r + 1.0 / x + f / 2.0 + f / x * (1.0 / 6 - f * (1.0 / 30 - f * (1.0 / 42)));
}

struct Job {
  int probe = -1;  // -1: healthy; else kind index * multiples + multiple index
  int joint = 0;
  int unit = 0;
  int cycle = 0;
};

}  // namespace

double unit_scale_dof(const std::vector<std::pair<double, double>>& variance_and_dof) {
  double sum = 0, sum2 = 0, sampling = 0, count = 0;
  for (const auto& [variance, dof] : variance_and_dof) {
    if (!(variance > 0.0) || dof < 1.0) continue;
    // Unbiased for log sigma_u^2: E log(chi2_k / k) = digamma(k / 2) - log(k / 2).
    const double l = std::log(variance) - (digamma(dof / 2) - std::log(dof / 2));
    sum += l;
    sum2 += l * l;
    sampling += trigamma(dof / 2);
    count += 1;
  }
  if (count < 3) return std::numeric_limits<double>::infinity();
  const double scatter = (sum2 - sum * sum / count) / (count - 1);
  const double excess = scatter - sampling / count;
  if (!(excess > 0.0)) return std::numeric_limits<double>::infinity();
  // Solve trigamma(nu / 2) = excess (trigamma decreases): bisect on log nu.
  double lo = std::log(0.1), hi = std::log(1e6);
  if (trigamma(std::exp(hi) / 2) > excess) return std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (trigamma(std::exp(mid) / 2) > excess ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

double friction_speed(const std::vector<std::vector<std::pair<double, double>>>& groups) {
  double cov = 0, var = 0;
  for (const auto& g : groups) {
    double sc = 0, sv = 0, count = 0;
    for (const auto& [c, v] : g) {
      if (std::isfinite(c) && std::isfinite(v)) sc += c, sv += v, count += 1;
    }
    if (count < 2) continue;
    for (const auto& [c, v] : g) {
      if (!std::isfinite(c) || !std::isfinite(v)) continue;
      cov += (c - sc / count) * (v - sv / count);
      var += (v - sv / count) * (v - sv / count);
    }
  }
  return var > 0.0 ? -cov / var : 0.0;
}

MeasuredTables measure_signatures(const SignatureMeasurement& s) {
  const plant::DeviceModel nominal = plant::load_device(s.device);
  const int n = nominal.description.joint_count();
  std::vector<plant::DeviceModel> units;
  for (int u = 0; u < s.units; ++u) {
    units.push_back(plant::manufacture_unit(nominal, s.seed + static_cast<std::uint64_t>(u)));
  }
  std::vector<Job> jobs;
  for (int u = 0; u < s.units; ++u) {
    for (int c = 0; c < s.cycles_per_unit; ++c) jobs.push_back({-1, 0, u, c});
  }
  const int fault_units = std::min(s.fault_units, s.units);
  const int multiples = static_cast<int>(s.multiples.size());
  const int probes = static_cast<int>(std::size(kProbes)) * multiples;
  for (int p = 0; p < probes; ++p) {
    for (int j = 0; j < n; ++j) {
      for (int u = 0; u < fault_units; ++u) jobs.push_back({p, j, u, 0});
    }
  }
  std::vector<Features> results(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      try {
        const Job& job = jobs[k];
        std::vector<plant::FaultSpec> faults;
        if (job.probe >= 0) {
          const plant::FaultKind kind = kProbes[static_cast<std::size_t>(job.probe / multiples)];
          const double multiple = s.multiples[static_cast<std::size_t>(job.probe % multiples)];
          faults.push_back(
              cycle::whole_cycle_fault(kind, job.joint, probe_magnitude(kind, multiple)));
        }
        // A fault run reuses its unit's healthy cycle 0 seed: the difference is the fault's.
        const auto unit = static_cast<std::size_t>(job.unit);
        const std::uint64_t seed =
            cycle::cycle_seed(s.seed + static_cast<std::uint64_t>(job.unit), job.cycle);
        results[k] =
            features_of(cycle::run_simulated_cycle(units[unit], seed, faults, s.calibration));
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
  const auto value = [&](std::size_t k, int j, std::size_t f) {
    return results[k][static_cast<std::size_t>(j)].value[f];
  };
  MeasuredTables out;
  out.device = nominal.description.name;
  out.joint_count = n;
  out.spread_dof = s.units * (s.cycles_per_unit - 1);
  out.spread.assign(static_cast<std::size_t>(n), Row{});
  out.unit_ratio.assign(static_cast<std::size_t>(n), Row{});
  out.scale_dof.assign(static_cast<std::size_t>(n), Row{});
  // healthy[u]: indices of unit u's healthy cycles, cycle 0 first.
  std::vector<std::vector<std::size_t>> healthy(static_cast<std::size_t>(s.units));
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].probe < 0) healthy[static_cast<std::size_t>(jobs[k].unit)].push_back(k);
  }
  // The friction feature's speed per joint from the healthy cycles, then applied to every
  // result (extract_features gave the Coulomb level alone: speed 0).
  constexpr auto kFriction = static_cast<std::size_t>(diagnostics::Feature::kCoulomb);
  constexpr auto kViscous = static_cast<std::size_t>(diagnostics::Feature::kViscous);
  for (int j = 0; j < n; ++j) {
    std::vector<std::vector<std::pair<double, double>>> groups;
    for (const auto& cycles : healthy) {
      groups.emplace_back();
      for (std::size_t k : cycles) {
        groups.back().emplace_back(value(k, j, kFriction), value(k, j, kViscous));
      }
    }
    const double w = friction_speed(groups);
    out.friction_speed_rad_per_s.push_back(w);
    for (auto& r : results) {
      auto& fv = r[static_cast<std::size_t>(j)].value;
      fv[kFriction] = diagnostics::friction_at_speed(fv[kFriction], fv[kViscous], w);
    }
  }
  for (int j = 0; j < n; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      double within = 0, dof = 0, mean_sum = 0, mean_sum2 = 0, unit_count = 0;
      std::vector<std::pair<double, double>> unit_variances;
      for (const auto& cycles : healthy) {
        double sum = 0, count = 0;
        for (std::size_t k : cycles) {
          if (std::isfinite(value(k, j, f))) sum += value(k, j, f), count += 1;
        }
        if (count < 2) continue;
        const double m = sum / count;
        double unit_within = 0;
        for (std::size_t k : cycles) {
          if (std::isfinite(value(k, j, f))) {
            unit_within += (value(k, j, f) - m) * (value(k, j, f) - m);
          }
        }
        within += unit_within;
        unit_variances.emplace_back(unit_within / (count - 1), count - 1);
        dof += count - 1;
        mean_sum += m;
        mean_sum2 += m * m;
        unit_count += 1;
      }
      const double sd = dof > 0 ? std::sqrt(within / dof) : 0.0;
      out.spread[jj][f] = std::isfinite(sd) ? sd : 0.0;
      out.scale_dof[jj][f] = unit_scale_dof(unit_variances);
      if (unit_count > 1 && sd > 0) {
        const double between = std::sqrt(
            std::max(0.0, (mean_sum2 - mean_sum * mean_sum / unit_count) / (unit_count - 1)));
        out.unit_ratio[jj][f] = between / sd;
      }
    }
  }
  for (int p = 0; p < probes; ++p) {
    for (int fj = 0; fj < n; ++fj) {
      diagnostics::Signature sig;
      const plant::FaultKind kind = kProbes[static_cast<std::size_t>(p / multiples)];
      sig.kind = kind;
      out.magnitudes.push_back(
          probe_magnitude(kind, s.multiples[static_cast<std::size_t>(p % multiples)]));
      sig.joint = fj + 1;
      sig.shift.assign(static_cast<std::size_t>(n), Row{});
      for (int j = 0; j < n; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        for (std::size_t f = 0; f < kFeatureCount; ++f) {
          double sum = 0, count = 0;
          for (std::size_t k = 0; k < jobs.size(); ++k) {
            if (jobs[k].probe != p || jobs[k].joint != fj) continue;
            const std::size_t h = healthy[static_cast<std::size_t>(jobs[k].unit)].front();
            const double d = value(k, j, f) - value(h, j, f);
            if (!std::isfinite(d)) continue;
            sum += d;
            count += 1;
          }
          const double sd = out.spread[jj][f];
          const double shift = count > 0 && sd > 0 ? sum / count / sd : 0.0;
          sig.shift[jj][f] = std::isfinite(shift) ? shift : 0.0;
        }
      }
      out.signatures.push_back(std::move(sig));
    }
  }
  return out;
}

std::string tables_as_cpp(const MeasuredTables& t, const std::string& symbol,
                          const std::string& command) {
  std::ostringstream out;
  char buf[64];
  const auto number = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  out << "// clang-format off\n"
      << "// Measured on the simulated " << t.device << " (generated; do not edit) with:\n//   "
      << command << "\n"
      << "// Re-measure after any change to the estimator, the plant or the device model.\n"
      << "// Features, in this order per joint: ";
  for (std::size_t f = 0; f < kFeatureCount; ++f) {
    out << (f ? ", " : "") << diagnostics::to_string(static_cast<diagnostics::Feature>(f));
  }
  out << ".\n// A 0 is a feature that did not vary or is not available (no scale to standardise "
         "by)."
      << "\n#include \"diagnostics/measured_models.hpp\"\n\nnamespace gravitas::diagnostics {\n"
      << "namespace {\n\n// Pooled within-unit cycle-to-cycle standard deviation, per joint.\n"
      << "constexpr double kSpread[] = {\n";
  for (const Row& r : t.spread) {
    out << "   ";
    for (double v : r) out << " " << number(v) << ",";
    out << "\n";
  }
  out << "};\n\n// Standardised shift of every joint's features, per (kind, faulty joint).\n"
      << "constexpr double kShift[][" << t.joint_count << " * kFeatureCount] = {\n";
  for (std::size_t i = 0; i < t.signatures.size(); ++i) {
    const auto& sig = t.signatures[i];
    out << "    {  // " << plant::to_string(sig.kind) << ", joint " << sig.joint << ", magnitude "
        << number(t.magnitudes[i]) << "\n";
    for (const Row& r : sig.shift) {
      out << "       ";
      for (double v : r) out << " " << number(v) << ",";
      out << "\n";
    }
    out << "    },\n";
  }
  out << "};\n\n// Degrees of freedom of a unit's own spread about kSpread (1e+300: units do not "
         "differ"
      << "\n// measurably).\nconstexpr double kScaleDof[] = {\n";
  for (const Row& r : t.scale_dof) {
    out << "   ";
    for (double v : r) out << " " << (std::isfinite(v) ? number(v) : std::string("1e+300")) << ",";
    out << "\n";
  }
  out << "};\n\n// Speed of the friction feature per joint, rad/s (coulomb + speed * viscous).\n"
      << "constexpr double kFrictionSpeed[] = {";
  for (std::size_t j = 0; j < t.friction_speed_rad_per_s.size(); ++j) {
    out << (j ? ", " : "") << number(t.friction_speed_rad_per_s[j]);
  }
  out << "};\n\nconstexpr SignatureRow kRows[] = {\n";
  for (std::size_t i = 0; i < t.signatures.size(); ++i) {
    out << "    {" << enumerator(t.signatures[i].kind) << ", " << t.signatures[i].joint
        << ", kShift[" << i << "]},\n";
  }
  out << "};\n\n}  // namespace\n\nextern const MeasuredModel " << symbol << ";\n"
      << "const MeasuredModel " << symbol << "{\"" << t.device << "\", " << t.joint_count << ", "
      << t.spread_dof << ", \"" << command << "\", kSpread, kRows, kScaleDof, kFrictionSpeed};\n\n"
      << "}  // namespace gravitas::diagnostics\n";
  return out.str();
}

std::string tables_summary(const MeasuredTables& t) {
  std::ostringstream out;
  char buf[160];
  out << "friction speed, rad/s, per joint:";
  for (double w : t.friction_speed_rad_per_s) out << " " << w;
  out << "\njoint feature                          spread      units/spread  scale dof\n";
  for (int j = 0; j < t.joint_count; ++j) {
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      const auto jj = static_cast<std::size_t>(j);
      std::snprintf(
          buf, sizeof buf, "%5d %-32s %-11.4g %-13.3g %.3g\n", j + 1,
          std::string(diagnostics::to_string(static_cast<diagnostics::Feature>(f))).c_str(),
          t.spread[jj][f], t.unit_ratio[jj][f], t.scale_dof[jj][f]);
      out << buf;
    }
  }
  return out.str();
}

}  // namespace gravitas::daemon::harness
