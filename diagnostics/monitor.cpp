#include "diagnostics/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "diagnostics/measured_models.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::diagnostics {
namespace {

using estimator::JointStatus;
using plant::FaultKind;

Level level_of(ChangeState s) {
  switch (s) {
    case ChangeState::kAlarm:
      return Level::kError;
    case ChangeState::kWarn:
      return Level::kWarn;
    default:
      return Level::kOk;
  }
}

using Ranked = std::optional<std::pair<FaultKind, double>>;  ///< nullopt: no hypothesis
constexpr Ranked ranked(FaultKind kind, double confidence) { return std::pair{kind, confidence}; }

/// What a failed self-test most likely means, by its cause (estimator/failure_cause.hpp). The
/// confidences follow which injected kinds ended in each check on the simulated two-link, in the
/// sampled library's development runs (`gravitas-harness sample --device two-link --count 250
/// --healthy 8 --healthy-cycles 100 --seed S --format json`, S = 101-108, 2,000 faults; not the
/// seeds the acceptance figures are measured on; each detected fault's `self_test_cause`): the
/// antagonism check caught 124 broken tendons and 14 tendons that had lost most of their
/// stiffness (neither holds tension against the other); the stuck check 210 stuck sensors; the
/// end-stop check 32 broken tendons (joints that stopped following); invalid or saturated sensor
/// samples 35 soft and 31 broken tendons (the joint rings or falls beyond its sensor's range, a
/// coin toss between the two: 12 soft of 27 on S = 101-104, 23 of 39 on 105-108; no sensor fault
/// at the sampled magnitudes, though a gross offset or gain would read out of range the same
/// way); current saturation 54 broken and 5 soft tendons; a tracking error that will not come
/// down is left to weak motors and stiff tendons. Kinds never seen for a check keep a small
/// share where the physics allows them (a stuck check on a joint hanging inside its range).
struct CauseHypotheses {
  estimator::FailureCause cause;
  std::array<Ranked, 3> ranked;
};

constexpr CauseHypotheses kCauseTable[] = {
    {estimator::FailureCause::kTendonAntagonism,
     {{ranked(FaultKind::kTendonBreak, 0.85), ranked(FaultKind::kTendonStiffness, 0.1),
       ranked(FaultKind::kMotorTorque, 0.05)}}},
    {estimator::FailureCause::kEndStop,
     {{ranked(FaultKind::kTendonBreak, 0.8), ranked(FaultKind::kMotorTorque, 0.1),
       ranked(FaultKind::kSensorStuck, 0.1)}}},
    {estimator::FailureCause::kSensorStuck,
     {{ranked(FaultKind::kSensorStuck, 0.9), ranked(FaultKind::kTendonBreak, 0.1), std::nullopt}}},
    {estimator::FailureCause::kTrackingDiverged,
     {{ranked(FaultKind::kMotorTorque, 0.55), ranked(FaultKind::kTendonBreak, 0.25),
       ranked(FaultKind::kTendonFriction, 0.2)}}},
    {estimator::FailureCause::kEstimateDiverged,
     {{ranked(FaultKind::kMotorTorque, 0.55), ranked(FaultKind::kTendonBreak, 0.25),
       ranked(FaultKind::kTendonFriction, 0.2)}}},
    {estimator::FailureCause::kInvalidSamples,
     {{ranked(FaultKind::kTendonStiffness, 0.5), ranked(FaultKind::kTendonBreak, 0.45),
       ranked(FaultKind::kSensorOffset, 0.05)}}},
    {estimator::FailureCause::kCurrentSaturated,
     {{ranked(FaultKind::kTendonBreak, 0.85), ranked(FaultKind::kTendonStiffness, 0.1),
       ranked(FaultKind::kMotorTorque, 0.05)}}},
    // The device or its driver said no: nothing is known about the joint's mechanics.
    {estimator::FailureCause::kHardwareRefused, {{std::nullopt, std::nullopt, std::nullopt}}},
    // Faster than the datasheet allows: a joint that fell (a tendon that stopped holding), a
    // drive that overpowered its model, or a sensor whose gain reads motion too large.
    {estimator::FailureCause::kVelocityLimit,
     {{ranked(FaultKind::kTendonBreak, 0.5), ranked(FaultKind::kMotorTorque, 0.3),
       ranked(FaultKind::kSensorGain, 0.2)}}},
};

/// Any other cause: a joint that does not calibrate, most often for a mechanical reason.
constexpr CauseHypotheses kOtherCause{
    estimator::FailureCause::kNone,
    {{ranked(FaultKind::kTendonBreak, 0.6), ranked(FaultKind::kMotorTorque, 0.25),
      ranked(FaultKind::kSensorStuck, 0.15)}}};

std::vector<FaultHypothesis> self_test_hypotheses(const estimator::JointResult& jr) {
  const CauseHypotheses* entry = &kOtherCause;
  for (const CauseHypotheses& c : kCauseTable) {
    if (c.cause == jr.cause) entry = &c;
  }
  const Evidence status{"status(" + std::string(estimator::joint_status_name(jr.status)) + ")", 1.0,
                        0.0};
  const Evidence cause{"cause(" + std::string(estimator::to_string(jr.cause)) + ")", 1.0, 0.0};
  std::vector<FaultHypothesis> out;
  for (const auto& ranked : entry->ranked) {
    if (ranked) out.push_back({ranked->first, jr.joint, ranked->second, {status, cause}});
  }
  return out;
}

/// Least-squares slope of the last values of one feature, per cycle.
double slope(const std::vector<std::array<double, kFeatureCount>>& recent, std::size_t f) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < recent.size(); ++i) {
    const double y = recent[i][f];
    if (!std::isfinite(y)) continue;
    const double x = static_cast<double>(i);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double den = n * sxx - sx * sx;
  return n >= 3 && den > 0 ? (n * sxy - sx * sy) / den : 0.0;
}

std::optional<Trend> trend_of(const DiagnosticsModel& model, const JointMonitorData& jd) {
  std::optional<Trend> best;
  double best_rate = 0.0;
  for (std::size_t f = 0; f < kFeatureCount; ++f) {
    const ChangeDetectorData& s = jd.streams[f];
    if (!model.watched[f] || s.state == ChangeState::kLearning || jd.recent.empty()) continue;
    const double b = slope(jd.recent, f);
    const double rate = b / s.sigma;
    if (std::abs(rate) <= std::abs(best_rate)) continue;
    best_rate = rate;
    Trend t;
    t.parameter = std::string(to_string(static_cast<Feature>(f)));
    t.slope_per_cycle = b;
    t.sigma_per_cycle = rate;
    const double current = jd.recent.back()[f];
    const double limit = s.mean + (b > 0 ? 1.0 : -1.0) * model.detector.jump_error_z * s.sigma;
    if (std::isfinite(current) && b != 0.0) {
      const double cycles = (limit - current) / b;
      if (cycles > 0.0) t.cycles_to_limit = cycles;
    }
    best = t;
  }
  return best;
}

/// Ranks every signature by how well it explains the deviations of all joints.
std::vector<FaultHypothesis> isolate(const DiagnosticsModel& model, const DiagnosticsData& data) {
  std::vector<double> similarity;
  for (const Signature& sig : model.signatures) {
    double dot = 0.0, zz = 0.0, ss = 0.0;
    for (std::size_t j = 0; j < data.joints.size() && j < sig.shift.size(); ++j) {
      for (std::size_t f = 0; f < kFeatureCount; ++f) {
        const ChangeDetectorData& s = data.joints[j].streams[f];
        if (!model.watched[f] || s.state == ChangeState::kLearning) continue;
        const double z = s.last_deviation;
        dot += z * sig.shift[j][f];
        zz += z * z;
        ss += sig.shift[j][f] * sig.shift[j][f];
      }
    }
    const double aligned = sig.two_sided ? std::abs(dot) : std::max(0.0, dot);
    similarity.push_back(zz > 0 && ss > 0 ? aligned / std::sqrt(zz * ss) : 0.0);
  }
  std::vector<FaultHypothesis> out;
  if (similarity.empty()) return out;
  const double top = *std::max_element(similarity.begin(), similarity.end());
  double total = 0.0;
  std::vector<double> weight(similarity.size());
  for (std::size_t i = 0; i < similarity.size(); ++i) {
    weight[i] = std::exp(model.isolation_sharpness * (similarity[i] - top));
    total += weight[i];
  }
  // A (kind, joint) may have several signatures (one per measured magnitude): its confidence is
  // the sum of theirs (the magnitude is not what is being asked), and its evidence the best
  // match. Ranked by that best match, so the isolated kind is the nearest signature's.
  std::vector<double> best(similarity.size(), -1.0);
  for (std::size_t i = 0; i < similarity.size(); ++i) {
    const Signature& sig = model.signatures[i];
    const auto same = std::find_if(out.begin(), out.end(), [&](const FaultHypothesis& h) {
      return h.kind == sig.kind && h.joint == sig.joint;
    });
    if (same == out.end()) {
      out.push_back(
          {sig.kind, sig.joint, weight[i] / total, {{"signature_similarity", similarity[i], 0.0}}});
      best[out.size() - 1] = similarity[i];
      continue;
    }
    const auto k = static_cast<std::size_t>(same - out.begin());
    same->confidence += weight[i] / total;
    if (similarity[i] > best[k]) {
      best[k] = similarity[i];
      same->evidence.front().value = similarity[i];
    }
  }
  std::vector<std::size_t> order(out.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return best[a] > best[b]; });
  std::vector<FaultHypothesis> ranked;
  for (std::size_t i = 0; i < order.size() && i < 3; ++i) ranked.push_back(out[order[i]]);
  return ranked;
}

}  // namespace

DiagnosticsModel make_diagnostics_model(const std::string& device_model, int joint_count) {
  DiagnosticsModel m;
  m.signatures = signatures_for(device_model, joint_count);
  if (const MeasuredModel* measured = measured_model(device_model, joint_count);
      measured != nullptr && !measured->spread.empty()) {
    // The measured spread's upper confidence bound: the scale is known only as well as it was
    // measured, and a scale taken too small inflates every false-alarm rate.
    const double factor = spread_upper_bound_factor(measured->spread_dof);
    m.prior.assign(static_cast<std::size_t>(joint_count), {});
    for (std::size_t j = 0; j < m.prior.size(); ++j) {
      for (std::size_t f = 0; f < kFeatureCount; ++f) {
        const std::size_t i = j * kFeatureCount + f;
        m.prior[j][f].sigma = factor * measured->spread[i];
        if (i < measured->scale_dof.size()) m.prior[j][f].dof = measured->scale_dof[i];
      }
    }
    m.friction_speed_rad_per_s.assign(measured->friction_speed_rad_per_s.begin(),
                                      measured->friction_speed_rad_per_s.end());
  }
  return m;
}

DeviceHealth assess(const DiagnosticsModel& model, DiagnosticsData& data,
                    const std::string& device_id, const estimator::CalibrationResult& result) {
  if (data.joints.size() < result.joints.size()) data.joints.resize(result.joints.size());
  ++data.cycles;
  DeviceHealth health;
  health.device_id = device_id;
  health.cycle = data.cycles;
  bool drift_alarm = false;
  for (std::size_t j = 0; j < result.joints.size(); ++j) {
    const estimator::JointResult& jr = result.joints[j];
    JointMonitorData& jd = data.joints[j];
    JointHealth jh;
    jh.joint = static_cast<int>(j) + 1;
    if (jr.status == JointStatus::kUnobservable) {
      jh.basis = Basis::kUnobservable;
      jh.message = "unobservable (" + jr.reason + "): gravity cannot self-test this joint";
      health.joints.push_back(std::move(jh));
      continue;
    }
    if (jr.status != JointStatus::kConverged) {
      ++jd.failed_cycles;
      jh.level = Level::kError;
      jh.basis = Basis::kSelfTest;
      jh.message = "self-test failed: " + std::string(estimator::joint_status_name(jr.status)) +
                   (jr.reason.empty() ? "" : " (" + jr.reason + ")");
      jh.evidence.push_back(
          {"status(" + std::string(estimator::joint_status_name(jr.status)) + ")", 1.0, 0.0});
      jh.hypotheses = self_test_hypotheses(jr);
      jh.baseline_ready = jd.streams[0].state != ChangeState::kLearning;
      health.joints.push_back(std::move(jh));
      continue;
    }
    jd.failed_cycles = 0;
    const FeatureVector fv = extract_features(
        jr, j < model.friction_speed_rad_per_s.size() ? model.friction_speed_rad_per_s[j] : 0.0);
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      if (!model.watched[f]) continue;
      update(model.detector, jd.streams[f], fv.value[f], fv.reported_sigma[f],
             j < model.prior.size() ? model.prior[j][f] : PriorScale{});
    }
    jd.recent.push_back(fv.value);
    const auto window = static_cast<std::size_t>(std::max(3, model.trend_window));
    if (jd.recent.size() > window) jd.recent.erase(jd.recent.begin());
    jh.baseline_ready = true;
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      const ChangeDetectorData& s = jd.streams[f];
      if (!model.watched[f]) continue;
      if (s.state == ChangeState::kLearning && std::isfinite(fv.value[f]))
        jh.baseline_ready = false;
      const Level l = level_of(s.state);
      if (l == Level::kOk) continue;
      jh.level = std::max(jh.level, l);
      jh.evidence.push_back({s.rule + "(" + std::string(to_string(static_cast<Feature>(f))) + ")",
                             s.rule_value, s.rule_threshold});
    }
    jh.trend = trend_of(model, jd);
    if (jh.level != Level::kOk) {
      drift_alarm = true;
      jh.basis = Basis::kDrift;
    }
    jh.message = jh.level == Level::kOk ? (jh.baseline_ready ? "healthy" : "learning baseline")
                                        : "parameter drift";
    health.joints.push_back(std::move(jh));
  }
  // A failed self-test explains itself, and the joint offset fit spreads its damage to the other
  // joints' estimates in the same cycle: their drift alarms then point at the failed joint.
  const JointHealth* failed = nullptr;
  for (const JointHealth& jh : health.joints) {
    if (jh.basis == Basis::kSelfTest && !jh.hypotheses.empty() &&
        (failed == nullptr ||
         jh.hypotheses.front().confidence > failed->hypotheses.front().confidence)) {
      failed = &jh;
    }
  }
  if (drift_alarm && failed != nullptr) {
    const std::vector<FaultHypothesis> inherited = failed->hypotheses;
    const int failed_joint = failed->joint;
    for (JointHealth& jh : health.joints) {
      if (jh.level == Level::kOk || !jh.hypotheses.empty()) continue;
      jh.hypotheses = inherited;
      jh.message = "parameter drift, most likely a consequence of joint " +
                   std::to_string(failed_joint) + "'s self-test failure";
    }
  } else if (drift_alarm) {
    const std::vector<FaultHypothesis> ranked = isolate(model, data);
    for (JointHealth& jh : health.joints) {
      if (jh.level == Level::kOk || !jh.hypotheses.empty()) continue;
      jh.hypotheses = ranked;
      if (!ranked.empty()) {
        std::ostringstream msg;
        msg << "parameter drift, most likely " << plant::to_string(ranked.front().kind)
            << " on joint " << ranked.front().joint;
        jh.message = msg.str();
      }
    }
  }
  // The cycle's own figures: a limit past which the result is doubtful speaks only when drift
  // does not already say as much or worse (the drift verdict explains more).
  for (std::size_t j = 0; j < result.joints.size(); ++j) {
    if (result.joints[j].status != JointStatus::kConverged) continue;
    JointHealth& jh = health.joints[j];
    CycleFinding finding = check_cycle_limits(model.limits, result.joints[j]);
    if (finding.level == Level::kOk) continue;
    jh.evidence.insert(jh.evidence.end(), finding.evidence.begin(), finding.evidence.end());
    if (finding.level > jh.level) {
      jh.level = finding.level;
      jh.basis = Basis::kCycleLimit;
      jh.message = std::move(finding.message);
    }
  }
  summarise(health);
  return health;
}

void rebaseline(DiagnosticsData& data, int joint) {
  for (std::size_t j = 0; j < data.joints.size(); ++j) {
    if (joint == 0 || static_cast<int>(j) + 1 == joint) data.joints[j] = JointMonitorData{};
  }
}

DeviceHealth with_age(const DiagnosticsModel& model, DeviceHealth health, double age_s) {
  if (model.stale_after_s > 0.0 && age_s > model.stale_after_s) {
    return mark_stale(std::move(health),
                      "no calibration for " + std::to_string(static_cast<long>(age_s)) + " s");
  }
  return health;
}

}  // namespace gravitas::diagnostics
