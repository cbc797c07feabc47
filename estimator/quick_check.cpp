#include "estimator/quick_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "estimator/batch_signals.hpp"
#include "estimator/calibration_io.hpp"
#include "estimator/gravity_compensation.hpp"
#include "estimator/least_squares.hpp"
#include "estimator/triangle_excitation.hpp"

namespace gravitas::estimator {

namespace {

using procedure::Io;
using procedure::kNan;

struct CauseName {
  CheckCause cause;
  std::string_view name;
};
constexpr std::array<CauseName, 9> kCauseNames{{
    {CheckCause::kNone, "none"},
    {CheckCause::kNotCalibrated, "not_calibrated"},
    {CheckCause::kSelfTest, "self_test"},
    {CheckCause::kFitFailed, "fit_failed"},
    {CheckCause::kGainChanged, "gain_changed"},
    {CheckCause::kOffsetChanged, "offset_changed"},
    {CheckCause::kTorqueChanged, "torque_changed"},
    {CheckCause::kFrictionChanged, "friction_changed"},
    {CheckCause::kResidualTooLarge, "residual_too_large"},
}};

// Figures of one joint from the joint fit. ok = false when the rows do not determine them.
struct SweepFit {
  bool ok = false;
  double gain_change = kNan;
  double offset_change_deg = kNan;
  double gravity_change = kNan;
  double friction_n_m = kNan;
  double residual_rms_n_m = kNan;
};

// |scaled reading| within which a joint counts as resting at mid-range (the PD move ends within
// a few thousandths).
constexpr double kRestTolerance = 0.01;
// Step of the numerical derivative of the holding torque, as a fraction of the half range.
constexpr double kDerivativeStep = 1e-3;
// Per sweep: the relative change of its drive's gravity torque, inertia (per scaled unit/s^2)
// and friction at the sweep speed (N m).
constexpr int kSweepColumns = 3;

// One linear fit over every swept joint's recording, linearised around the last calibration: the
// gain and offset changes of every swept joint are shared by all sweeps (a proximal joint's offset
// moves a distal joint's gravity torque too, so fitted alone the distal sweep would take the
// blame), and each sweep has its own gravity scale, inertia and friction.
std::vector<SweepFit> fit_sweeps(const CalibrationModel& m, const QuickCheckOptions& o,
                                 const GravityCompensationModel& comp, const QuickCheckData& data,
                                 const std::vector<int>& swept) {
  const auto count_swept = static_cast<int>(swept.size());
  std::vector<SweepFit> out(swept.size());
  if (count_swept == 0) return out;
  const BatchOptions& b = m.options.batch.fit;
  const double dt = m.description.period_s;
  const int n = m.description.joint_count();
  const int columns = count_swept * (2 + kSweepColumns);
  const double eps = m.options.control.coulomb_velocity_scale;
  const double block_s = m.options.batch.block_s;

  struct Rows {
    std::vector<double> s, tau, rate, acceleration;
    std::vector<std::size_t> rows;
    plant::JointVector rest_v;  ///< mean reading of every joint over the sweep (locked ones)
    int first_block = 0;
    int blocks = 0;
  };
  std::vector<Rows> prepared(swept.size());
  int blocks = 0;
  for (int a = 0; a < count_swept; ++a) {
    const int j = swept[static_cast<std::size_t>(a)];
    const auto u = static_cast<std::size_t>(j);
    const RecordedSegment& seg = data.sweeps[u];
    Rows& p = prepared[static_cast<std::size_t>(a)];
    const std::size_t count = seg.valid.size();
    p.rest_v = plant::JointVector::Zero(n);
    for (int k = 0; k < n; ++k) {
      const auto& v = seg.position_v[static_cast<std::size_t>(k)];
      double sum = 0.0;
      for (const double x : v) sum += x;
      p.rest_v(k) = v.empty() ? 0.0 : sum / static_cast<double>(v.size());
    }
    std::vector<double> raw(count);
    for (std::size_t i = 0; i < count; ++i) raw[i] = m.scaling[u].to_scaled(seg.position_v[u][i]);
    smooth_zero_phase(raw, b.smoothing_omega_rad_per_s, b.smoothing_stages, dt, p.s);
    smooth_zero_phase(seg.torque_n_m[0], b.smoothing_omega_rad_per_s, b.smoothing_stages, dt,
                      p.tau);
    differentiate(p.s, dt, p.rate, p.acceleration);
    const auto edge = static_cast<std::size_t>(std::ceil(b.edge_s / dt));
    // The second half of the soft start already sweeps fast enough to carry gravity information.
    const auto first = std::max(edge, static_cast<std::size_t>(0.5 * o.soft_start_s / dt));
    for (std::size_t i = first; i + edge < count; i += static_cast<std::size_t>(b.decimation)) {
      if (seg.valid[i] != 0) p.rows.push_back(i);
    }
    p.rows = fast_rows(p.rows, p.rate, o.min_speed_fraction);
    p.first_block = blocks;
    p.blocks = std::max(1, static_cast<int>(std::ceil(static_cast<double>(count) * dt / block_s)));
    blocks += p.blocks;
  }

  NormalEquations ne(columns, blocks);
  GravityCompensationData gd;
  plant::JointVector pos(n), hold(n);
  Eigen::VectorXd x(columns);
  std::vector<Eigen::VectorXd> xs;
  std::vector<double> ys;
  std::vector<int> sweep_of_row;
  for (int a = 0; a < count_swept; ++a) {
    const int j = swept[static_cast<std::size_t>(a)];
    const Rows& p = prepared[static_cast<std::size_t>(a)];
    for (const std::size_t i : p.rows) {
      pos = p.rest_v;
      pos(j) = m.scaling[static_cast<std::size_t>(j)].to_volts(p.s[i]);
      holding_torque(comp, gd, pos, hold);
      const double g = hold(j);
      x.setZero();
      for (int c = 0; c < count_swept; ++c) {
        const int k = swept[static_cast<std::size_t>(c)];
        const double hq = kDerivativeStep * m.scaling[static_cast<std::size_t>(k)].half_range_v;
        const double qk = pos(k);
        pos(k) = qk + hq;
        holding_torque(comp, gd, pos, hold);
        const double up = hold(j);
        pos(k) = qk - hq;
        holding_torque(comp, gd, pos, hold);
        pos(k) = qk;
        const double dg_dq = (up - hold(j)) / (2.0 * hq);
        // theta = (alpha + da) q + beta + db reads like the last calibration at
        // q + (da q + db) / alpha.
        const double alpha = comp.gain_deg_per_v(k);
        x(2 * c) = dg_dq * qk / alpha;
        x(2 * c + 1) = dg_dq / alpha;
      }
      const int base = 2 * count_swept + kSweepColumns * a;
      x(base) = g;
      x(base + 1) = p.acceleration[i];
      x(base + 2) = std::tanh(p.rate[i] / eps);
      const int block =
          p.first_block +
          std::min(p.blocks - 1, static_cast<int>(static_cast<double>(i) * dt / block_s));
      const double y = p.tau[i] - g;
      ne.add(x, y, block);
      xs.push_back(x);
      ys.push_back(y);
      sweep_of_row.push_back(a);
    }
  }
  if (ne.rows() < 4 * columns) return out;
  const LinearFit fit = ne.solve();
  if (!fit.ok) return out;
  std::vector<bool> identifiable(swept.size(), true);
  for (const int c : fit.unidentifiable) {
    const int a = c < 2 * count_swept ? c / 2 : (c - 2 * count_swept) / kSweepColumns;
    identifiable[static_cast<std::size_t>(a)] = false;
  }
  std::vector<double> rss(swept.size(), 0.0);
  std::vector<long> rows(swept.size(), 0);
  for (std::size_t r = 0; r < xs.size(); ++r) {
    const double e = ys[r] - xs[r].dot(fit.parameters);
    const auto a = static_cast<std::size_t>(sweep_of_row[r]);
    rss[a] += e * e;
    ++rows[a];
  }
  for (int a = 0; a < count_swept; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    if (!identifiable[ua] || rows[ua] < 4 * (2 + kSweepColumns)) continue;
    const int k = swept[ua];
    const int base = 2 * count_swept + kSweepColumns * a;
    SweepFit& f = out[ua];
    f.ok = true;
    f.gain_change = fit.parameters(2 * a) / comp.gain_deg_per_v(k);
    f.offset_change_deg = fit.parameters(2 * a + 1);
    f.gravity_change = fit.parameters(base);
    f.friction_n_m = fit.parameters(base + 2);
    f.residual_rms_n_m = std::sqrt(rss[ua] / static_cast<double>(rows[ua]));
  }
  return out;
}

std::string figure(const char* what, double value, const char* unit, double limit) {
  char text[160];
  std::snprintf(text, sizeof text, "%s %+.4g%s is beyond its threshold %.4g%s", what, value, unit,
                limit, unit);
  return text;
}

// The verdict of a completed sweep's fit (the self-tests have passed): its figures against the
// reference sweep's, or, without a reference, only the calibration's own residual limit.
void judge(const CalibrationModel& m, const QuickCheckOptions& o, const JointResult& last,
           const JointCheck* reference, const SweepFit& f, JointCheck& c) {
  if (!f.ok) {
    c.passed = false;
    c.cause = CheckCause::kFitFailed;
    c.reason = "the sweep's samples do not determine the gain and offset changes";
    return;
  }
  c.gain_change = f.gain_change;
  c.offset_change_deg = f.offset_change_deg;
  c.gravity_change = f.gravity_change;
  c.friction_n_m = f.friction_n_m;
  const double moment = std::abs(last.gravity_moment_n_m);
  c.residual_fraction = moment > 0.0 ? f.residual_rms_n_m / moment : kNan;
  if (reference == nullptr || !reference->checked || reference->cause != CheckCause::kNone) {
    if (!(c.residual_fraction <= m.options.self_test.max_residual_fraction)) {
      c.cause = CheckCause::kResidualTooLarge;
      c.reason =
          figure("the torque residual", 100.0 * c.residual_fraction, " % of the gravity moment",
                 100.0 * m.options.self_test.max_residual_fraction);
    }
    c.passed = c.cause == CheckCause::kNone;
    return;
  }
  c.referenced = true;
  const double gain_half = 0.5 * (last.gain_ci95_deg_per_v[1] - last.gain_ci95_deg_per_v[0]);
  const double offset_half = 0.5 * (last.offset_ci95_deg[1] - last.offset_ci95_deg[0]);
  c.max_gain_drift = o.max_gain_drift;
  if (std::isfinite(gain_half)) {
    c.max_gain_drift =
        std::max(c.max_gain_drift, o.interval_factor * gain_half / std::abs(last.gain_deg_per_v));
  }
  c.max_offset_drift_deg = o.max_offset_drift_deg;
  if (std::isfinite(offset_half)) {
    c.max_offset_drift_deg = std::max(c.max_offset_drift_deg, o.interval_factor * offset_half);
  }
  if (const auto u = static_cast<std::size_t>(c.joint - 1); u < o.joint_spread.size()) {
    c.max_gain_drift = std::max(c.max_gain_drift, o.spread_factor * o.joint_spread[u].gain_drift);
    c.max_offset_drift_deg =
        std::max(c.max_offset_drift_deg, o.spread_factor * o.joint_spread[u].offset_drift_deg);
  }
  c.gain_drift = c.gain_change - reference->gain_change;
  c.offset_drift_deg = c.offset_change_deg - reference->offset_change_deg;
  c.gravity_drift = c.gravity_change - reference->gravity_change;
  c.friction_drift = c.friction_n_m / reference->friction_n_m - 1.0;
  c.residual_growth = c.residual_fraction / reference->residual_fraction;
  if (!(std::abs(c.gain_drift) <= c.max_gain_drift)) {
    c.cause = CheckCause::kGainChanged;
    c.reason = figure("the gain change", 100.0 * c.gain_drift, " %", 100.0 * c.max_gain_drift);
  } else if (!(std::abs(c.offset_drift_deg) <= c.max_offset_drift_deg)) {
    c.cause = CheckCause::kOffsetChanged;
    c.reason = figure("the offset change", c.offset_drift_deg, " deg", c.max_offset_drift_deg);
  } else if (!(std::abs(c.gravity_drift) <= o.max_gravity_drift)) {
    c.cause = CheckCause::kTorqueChanged;
    c.reason = figure("the change of the gravity torque", 100.0 * c.gravity_drift, " %",
                      100.0 * o.max_gravity_drift);
  } else if (!(std::abs(c.friction_drift) <= o.max_friction_drift)) {
    c.cause = CheckCause::kFrictionChanged;
    c.reason =
        figure("the friction change", 100.0 * c.friction_drift, " %", 100.0 * o.max_friction_drift);
  } else if (!(c.residual_growth <= o.max_residual_growth)) {
    c.cause = CheckCause::kResidualTooLarge;
    c.reason =
        figure("the torque residual's growth", c.residual_growth, "x", o.max_residual_growth);
  }
  c.passed = c.cause == CheckCause::kNone;
}

// The online self-tests' verdict of a sweep (kNone: passed).
FailureCause self_test(const CalibrationModel& m, Io& io, int j, bool completed,
                       std::string& reason) {
  const procedure::JointStats& st = io.stats(j);
  if (!io.refusal(j).empty()) {
    reason = io.refusal(j);
    return FailureCause::kHardwareRefused;
  }
  if (!completed) {
    reason = st.abort_reason.empty() ? "the sweep ended early" : st.abort_reason;
    return st.abort_cause == FailureCause::kNone ? FailureCause::kTrackingDiverged : st.abort_cause;
  }
  const double samples = static_cast<double>(std::max(1L, st.samples));
  if (static_cast<double>(st.bad) / samples > m.options.self_test.max_bad_sample_fraction) {
    reason = std::to_string(st.bad) + " of " + std::to_string(st.samples) +
             " sensor samples were invalid or saturated";
    return FailureCause::kInvalidSamples;
  }
  if (static_cast<double>(st.current_saturated) / samples >
      m.options.self_test.max_current_saturation_fraction) {
    reason = "the motors were at their current limit for " + std::to_string(st.current_saturated) +
             " of " + std::to_string(st.samples) + " samples";
    return FailureCause::kCurrentSaturated;
  }
  return FailureCause::kNone;
}

}  // namespace

std::string_view to_string(CheckCause cause) {
  for (const CauseName& c : kCauseNames) {
    if (c.cause == cause) return c.name;
  }
  return "none";
}

std::optional<CheckCause> check_cause_from_string(std::string_view name) {
  for (const CauseName& c : kCauseNames) {
    if (c.name == name) return c.cause;
  }
  return std::nullopt;
}

void validate(const QuickCheckOptions& o) {
  if (!(o.soft_start_s >= 0.0) || !(o.period_s > 0.0) || o.periods < 1) {
    throw std::invalid_argument(
        "quick check: the soft start must be >= 0 s, the period > 0 s and periods >= 1");
  }
  if (!(o.min_speed_fraction >= 0.0 && o.min_speed_fraction < 1.0)) {
    throw std::invalid_argument("quick check: min_speed_fraction must lie in [0, 1)");
  }
  if (!(o.max_gain_drift > 0.0) || !(o.max_offset_drift_deg > 0.0) ||
      !(o.max_gravity_drift > 0.0) || !(o.max_friction_drift > 0.0) ||
      !(o.max_residual_growth > 1.0) || !(o.interval_factor >= 0.0) || !(o.spread_factor >= 0.0)) {
    throw std::invalid_argument(
        "quick check: every threshold must be positive, the residual growth above 1");
  }
  for (const CheckSpread& spread : o.joint_spread) {
    if (!(spread.gain_drift >= 0.0) || !(spread.offset_drift_deg >= 0.0) ||
        !std::isfinite(spread.gain_drift) || !std::isfinite(spread.offset_drift_deg)) {
      throw std::invalid_argument("quick check: a joint's spread must be finite and >= 0");
    }
  }
}

QuickCheckOptions quick_check_options_for(const plant::DeviceDescription& description) {
  QuickCheckOptions o;
  if (const MeasuredCheckSpread* measured =
          measured_check_spread(description.name, description.joint_count())) {
    o.joint_spread.assign(measured->joints.begin(), measured->joints.end());
  }
  return o;
}

CheckResult check(const CalibrationModel& m, const QuickCheckOptions& o, QuickCheckData& data,
                  plant::HardwareInterface& hw, const CalibrationResult& last,
                  const CheckResult* reference, const std::stop_token& stop) {
  validate(o);
  const int n = m.description.joint_count();
  CheckResult result;
  result.device = m.description.name;
  result.seed = last.seed;
  result.reference = reference == nullptr;
  result.options = o;
  result.joints.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) result.joints[static_cast<std::size_t>(j)].joint = j + 1;
  const std::vector<int> observable = procedure::observable_joints(m);

  GravityCompensationModel comp;
  std::string not_calibrated;
  if (last.interrupted || last.status != "ok") {
    not_calibrated = "the last calibration did not converge (status '" + last.status + "')";
  } else {
    try {
      comp = make_gravity_compensation(m.description, last);
    } catch (const std::invalid_argument& e) {
      not_calibrated = e.what();
    }
  }
  if (!not_calibrated.empty()) {
    for (const int j : observable) {
      JointCheck& c = result.joints[static_cast<std::size_t>(j)];
      c.passed = false;
      c.cause = CheckCause::kNotCalibrated;
      c.reason = not_calibrated;
    }
    result.status = "failed";
    result.needs_calibration = true;
    return result;
  }

  Io io(m, hw, stop);
  io.lock_all();
  const auto interrupted = [&] {
    io.lock_all();
    result.interrupted = true;
    result.interruption = io.interruption();
    result.needs_calibration = false;
    result.status = "interrupted";
    result.sim_time_s = io.sim_time_s;
    for (int j = 0; j < n; ++j) {
      JointCheck& c = result.joints[static_cast<std::size_t>(j)];
      c = JointCheck{};
      c.joint = j + 1;
      c.reason = io.interruption_reason();
    }
    return result;
  };
  {
    procedure::MaskGuard g;
    io.read(g.mask);
  }
  const double dt = m.description.period_s;
  const double eps = m.options.control.coulomb_velocity_scale;
  const double range = m.options.excitation.range_fraction;
  GravityCompensationData gd;
  plant::JointVector hold(n);
  data.sweeps.resize(static_cast<std::size_t>(n));
  std::vector<int> swept;
  swept.reserve(observable.size());
  // Quintic move of joint j (unlocked) to mid-range under PD with the gravity feed-forward;
  // its samples describe no sweep, so they leave the joint's statistics as they were.
  const auto to_mid_range = [&](int j) {
    const procedure::JointStats saved = io.stats(j);
    const double from = io.scaled(j);
    const double move_s = m.options.control.move_s;
    (void)procedure::run_pd(
        m, io, {j}, move_s,
        [&](std::size_t, double t) { return quintic_move(from, 0.0, move_s, t); },
        [&](std::size_t, double, const ReferenceSample&) {
          holding_torque(comp, gd, io.position(), hold);
          return hold(j);
        },
        nullptr);
    io.stats(j) = saved;
  };
  // Every sweep must see the other joints where every other check's sweep saw them: the check's
  // model error depends on the pose (on six-dof the wrist read 0.1 deg apart when the reference
  // started from where the calibration had left the arm). A joint away from mid-range goes
  // there first.
  for (const int j : observable) {
    if (std::abs(io.scaled(j)) <= kRestTolerance) continue;
    if (io.stopped()) return interrupted();
    io.unlock(j);
    to_mid_range(j);
    io.lock(j);
    if (io.stopped()) return interrupted();
  }
  for (const int j : observable) {
    if (io.stopped()) return interrupted();
    const auto u = static_cast<std::size_t>(j);
    const JointResult& lj = last.joints[u];
    JointCheck& c = result.joints[u];
    c.checked = true;
    const double started = io.sim_time_s;
    const double coulomb =
        std::isfinite(lj.coulomb_friction_n_m) ? std::max(0.0, lj.coulomb_friction_n_m) : 0.0;
    const auto feed_forward = [&](std::size_t, double, const ReferenceSample& r) {
      holding_torque(comp, gd, io.position(), hold);
      return hold(j) + coulomb * std::tanh(r.velocity / eps);
    };
    io.unlock(j);
    TriangleExcitation ex;
    ex.low = -range;
    ex.high = range;
    ex.period_s = o.period_s;
    ex.corner_blend_s = m.options.excitation.corner_blend_s;
    ex.soft_start_s = o.soft_start_s;
    ex.start = io.scaled(j);
    validate(ex);
    const double duration_s = o.soft_start_s + o.periods * o.period_s;
    procedure::prepare_segment(data.sweeps[u], n, {j},
                               static_cast<std::size_t>(std::llround(duration_s / dt)) + 4);
    const bool completed = procedure::run_pd(
        m, io, {j}, duration_s, [&](std::size_t, double t) { return evaluate(ex, t); },
        feed_forward, &data.sweeps[u]);
    if (io.stopped()) return interrupted();
    if (!io.stats(j).stuck) {
      to_mid_range(j);  // before the brake
      if (io.stopped()) return interrupted();
    }
    io.lock(j);
    c.sim_time_s = io.sim_time_s - started;
    std::string reason;
    const FailureCause st = self_test(m, io, j, completed, reason);
    if (st != FailureCause::kNone) {
      c.passed = false;
      c.cause = CheckCause::kSelfTest;
      c.self_test = st;
      c.reason = reason;
    } else {
      swept.push_back(j);
    }
  }
  io.lock_all();
  // The sweeps whose self-tests passed, fitted together (offline: after every joint is braked).
  const std::vector<SweepFit> fits = fit_sweeps(m, o, comp, data, swept);
  // The fit's model error depends on which sweeps it holds: with one missing, the others'
  // drifts from a reference fitted on all of them mean nothing (a stuck joint-2 sensor moved
  // joint 1's offset by 0.47 deg), so they are judged as without a reference.
  const bool comparable = reference != nullptr &&
                          reference->joints.size() == result.joints.size() &&
                          swept.size() == observable.size();
  for (std::size_t a = 0; a < swept.size(); ++a) {
    const auto u = static_cast<std::size_t>(swept[a]);
    const JointCheck* ref = comparable ? &reference->joints[u] : nullptr;
    judge(m, o, last.joints[u], ref, fits[a], result.joints[u]);
  }
  bool all_passed = true;
  for (const JointCheck& c : result.joints) all_passed = all_passed && c.passed;
  result.sim_time_s = io.sim_time_s;
  result.status = all_passed ? "ok" : "failed";
  result.needs_calibration = !all_passed;
  return result;
}

}  // namespace gravitas::estimator
