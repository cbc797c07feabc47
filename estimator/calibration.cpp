#include "estimator/calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "estimator/antagonism_probe.hpp"
#include "estimator/backlash_probe.hpp"
#include "estimator/calibration_io.hpp"
#include "estimator/gain_phase.hpp"
#include "estimator/gravity_polynomial.hpp"
#include "estimator/joint_verdict.hpp"
#include "estimator/lag_filter.hpp"
#include "estimator/least_squares.hpp"
#include "estimator/paper_offset_phase.hpp"
#include "estimator/pose_sweep.hpp"
#include "estimator/triangle_excitation.hpp"
#include "plant/demand.hpp"
#include "plant/transmission_map.hpp"

namespace gravitas::estimator {

namespace {

// A planar chain's axes and centres of mass lie in the plane to rounding of the device file.
constexpr double kPlanarTolerance = 1e-9;
// The cosine refinement searches the rate within this factor of the adaptive polynomial's
// (whose gain is within a few percent), or of 1 when the polynomial gave none.
constexpr double kCosineSearchRatio = 1.3;
constexpr double kCosineBlindSearchRatio = 3.0;
// A locked joint this close to mid-range (scaled units) starts its gain phase where it is.
constexpr double kAtRestTolerance = 0.02;
// Floor of a joint's residual RMS where it weights the offset fit's rows (a noiseless model).
constexpr double kMinResidualN_m = 1e-6;

// The in-plane angles of a planar two-link chain (axes along the base z, gravity in the plane),
// which the paper's expanded offset model needs; throws otherwise.
PlanarAngles planar_two_link_angles(const plant::DeviceDescription& d, const ChainModel& chain) {
  const std::string why =
      "method 'paper' runs the paper's two-link offset phase, which needs a planar two-link "
      "chain (both axes along the base z axis, gravity perpendicular to them, link 1's centre of "
      "mass on the line to joint 2); device '" +
      d.name + "' is not one: use method 'default'";
  if (d.joint_count() != 2 || chain.terms != 2) throw std::invalid_argument(why);
  PlanarAngles pa;
  for (int j = 0; j < 2; ++j) {
    const auto& jd = d.joints[static_cast<std::size_t>(j)];
    const Eigen::Matrix3d& r = jd.placement.rotation;
    if (std::abs(r(2, 2) - 1.0) > kPlanarTolerance) throw std::invalid_argument(why);
    pa.rho[j] = std::atan2(r(1, 0), r(0, 0));
    pa.com[j] = std::atan2(jd.com_direction.y(), jd.com_direction.x());
    if (std::abs(jd.com_direction.z()) > kPlanarTolerance * jd.com_direction.norm()) {
      throw std::invalid_argument(why);
    }
  }
  if (std::abs(d.gravity_m_per_s2.z()) > kPlanarTolerance * d.gravity_m_per_s2.norm()) {
    throw std::invalid_argument(why);
  }
  pa.gravity = std::atan2(d.gravity_m_per_s2.y(), d.gravity_m_per_s2.x());
  return pa;
}

}  // namespace

CalibrationModel make_calibration_model(const plant::DeviceDescription& description,
                                        const CalibrationOptions& options) {
  validate_options(options, description);
  CalibrationModel m;
  m.description = description;
  m.options = options;
  m.options.control.law.dt_s = description.period_s;
  m.chain = make_chain_model(description);
  for (int j = 0; j < description.joint_count(); ++j) {
    const auto& jd = description.joints[static_cast<std::size_t>(j)];
    m.scaling.push_back(scaling_for_joint(jd));
    const double tmax = plant::max_joint_torque_n_m(description, j);
    if (!(tmax > 0.0) || !std::isfinite(tmax)) {
      throw std::invalid_argument("joint '" + jd.name +
                                  "': the transmission datasheet gives no usable torque");
    }
    m.max_torque_n_m.push_back(tmax);
    m.unobservable_reason.push_back(structural_unobservability(m.chain, j));
  }
  if (options.method == Method::kPaper) m.planar = planar_two_link_angles(description, m.chain);
  if (options.method == Method::kDefault && options.batch.refine &&
      options.batch.measured_interval_prior) {
    m.interval_prior = measured_interval_prior(description.name, description.joint_count());
  }
  return m;
}

using namespace procedure;  // the phases of the procedure, one file each

CalibrationResult calibrate(const CalibrationModel& m, CalibrationData& data,
                            plant::HardwareInterface& hw, const std::stop_token& stop,
                            CalibrationObserver* observer) {
  const CalibrationOptions& o = m.options;
  const int n = m.description.joint_count();
  const double dt = m.description.period_s;
  if (hw.joint_count() != n) {
    throw std::invalid_argument("calibrate: the hardware has " + std::to_string(hw.joint_count()) +
                                " joints, the model " + std::to_string(n));
  }
  CalibrationResult result;
  result.device = m.description.name;
  result.method = std::string(to_string(o.method));
  result.joints.resize(static_cast<std::size_t>(n));
  data.sweeps.resize(static_cast<std::size_t>(n));
  const auto trace_capacity = static_cast<std::size_t>(o.gain.phase_s * o.trace_rate_hz) + 8;
  data.trace_time.clear();
  data.trace_time.reserve(trace_capacity);
  data.trace_values.assign(trace_capacity,
                           std::vector<double>(static_cast<std::size_t>(kMaxParameters)));
  Io io(m, hw, stop, observer);
  io.lock_all();
  // After a stop, a refusal of motion or a take-over: brake every joint (no command has been
  // sent since it was seen) and hand back a result that claims nothing.
  const auto interrupted = [&] {
    io.lock_all();
    result.interrupted = true;
    result.interruption = io.interruption();
    result.interruption_reason = io.interruption_reason();
    result.interrupted_at_s = io.interrupted_at_s();
    result.status = "interrupted";
    result.sim_time_s = io.sim_time_s;
    result.gravity_model.clear();
    for (int j = 0; j < n; ++j) {
      JointResult& jr = result.joints[static_cast<std::size_t>(j)];
      jr = JointResult{};
      jr.joint = j + 1;
      jr.reason = io.interruption_reason();
      if (!io.refusal(j).empty()) jr.reason += "; " + io.refusal(j);
    }
    return result;
  };

  struct PerJoint {
    bool phase1_ok = false;
    FrictionFit friction;
    GainPhaseOutcome gain;
    PolynomialRecovery recovery;
    CosineFit cosine;
    double gain_deg_per_v = kNan;
    double gain_sd = kNan;
    double gravity_offset_deg = kNan;
    double lock_v = 0.0;
    std::string failure;
    FailureCause failure_cause = FailureCause::kNone;
    JointStatus failure_status = JointStatus::kNotConverged;
    int gain_attempts = 1;
    std::string tendon_failure;  ///< what the antagonism test found (empty: both tendons pull)
    double reversal_distortion = kNan;  ///< what the backlash probe measured
  };
  std::vector<PerJoint> pj(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    pj[static_cast<std::size_t>(j)].lock_v = m.scaling[static_cast<std::size_t>(j)].center_v;

  const std::vector<int> observable = observable_joints(m);
  const int steps = static_cast<int>(observable.size()) + 1;
  int step = 0;
  // Every joint rests at mid-range while the others are calibrated.
  {
    MaskGuard g;
    io.read(g.mask);
  }
  for (int j : observable) {
    if (io.stopped()) return interrupted();
    const auto u = static_cast<std::size_t>(j);
    PerJoint& J = pj[u];
    io.unlock(j);
    // Friction identification under PD control at two speeds.
    const double friction_s =
        2 * o.friction.soft_start_s +
        o.friction.periods * (o.friction.slow_period_s + o.friction.fast_period_s);
    prepare_segment(data.friction, n, {j}, static_cast<std::size_t>(friction_s / dt) + 4);
    data.friction.first = static_cast<std::size_t>(o.friction.soft_start_s / dt);
    bool ok = true;
    if (o.friction.periods > 0) io.set_phase(j + 1, "friction", step, steps);
    for (int speed = 0; speed < 2 && ok && o.friction.periods > 0; ++speed) {
      TriangleExcitation ex;
      ex.low = -o.excitation.range_fraction;
      ex.high = o.excitation.range_fraction;
      ex.period_s = speed == 0 ? o.friction.slow_period_s : o.friction.fast_period_s;
      ex.corner_blend_s = o.excitation.corner_blend_s;
      ex.soft_start_s = o.friction.soft_start_s;
      ex.start = io.scaled(j);
      ok = run_pd(
          m, io, {j}, o.friction.soft_start_s + o.friction.periods * ex.period_s,
          [&](std::size_t, double t) { return evaluate(ex, t); },
          [](std::size_t, double, const ReferenceSample&) { return 0.0; }, &data.friction);
    }
    if (ok && o.friction.periods > 0) {
      J.friction = fit_friction(series_of(data.friction, m, 0, o.batch.block_s), o.batch.fit);
    }
    const double coulomb = J.friction.ok ? std::max(0.0, J.friction.coulomb_n_m) : 0.0;
    const auto relabel_trace = [&](const char* to) {
      for (TracePoint& tp : result.trace) {
        if (tp.joint == j + 1 && tp.phase == "gain") tp.phase = to;
      }
    };
    // A move to rest at mid-range between phases.
    const auto rest_at_mid_range = [&](const Eigen::VectorXd& poly) {
      return move_between_phases(m, io, j, 0.0, poly);
    };
    // Every gain run (the first and a repeat alike) starts at rest at mid-range, so the runs of
    // successive cycles start alike. A joint that was locked there is at rest already; after a
    // friction phase it arrives at full speed.
    io.set_phase(j + 1, "gain", step, steps);
    if (ok && o.gain.start_from_rest &&
        (o.friction.periods > 0 || std::abs(io.scaled(j)) > kAtRestTolerance)) {
      ok = rest_at_mid_range(Eigen::VectorXd::Zero(1));
    }
    for (int w = 0; ok && w < o.gain.warmup_runs; ++w) {
      J.gain = run_gain_phase(m, data, io, j, coulomb, result);  // reported if it fails
      ok = J.gain.completed;
      relabel_trace("gain_warmup");
    }
    if (ok) {
      J.gain = run_gain_phase(m, data, io, j, coulomb, result);
      ok = J.gain.completed;
      for (int attempt = 2; ok && std::isnan(J.gain.converged_at_s) && attempt <= o.gain.attempts;
           ++attempt) {
        relabel_trace("gain_unsettled");  // kept in the result, marked: nothing is lost
        // The repeat starts from mid-range like the first run: started where the first run
        // ended, its sweeps covered another phase of the triangle and the fitted gain and offset
        // moved by several times their cycle-to-cycle spread (a false drift alarm).
        (void)rest_at_mid_range(J.gain.final_estimate.tail(o.polynomial_degree + 1));
        J.gain = run_gain_phase(m, data, io, j, coulomb, result);
        ok = J.gain.completed;
        J.gain_attempts = attempt;
      }
    }
    if (ok) {
      const Eigen::VectorXd poly = J.gain.final_estimate.tail(o.polynomial_degree + 1);
      J.recovery = recover_gain_offset(poly, m.scaling[u], J.gain.visited_min, J.gain.visited_max);
      if (o.batch.refine) {
        const double h = m.scaling[u].half_range_v;
        const double k0 =
            J.recovery.ok ? std::abs(J.recovery.gain_deg_per_v) * kRadPerDeg * h : 1.0;
        J.cosine = fit_cosine(series_of(data.sweeps[u], m, 0, o.batch.block_s), o.batch.fit, k0,
                              J.recovery.ok ? kCosineSearchRatio : kCosineBlindSearchRatio);
      }
    }
    // Return to mid-range under PD with the polynomial's gravity feed-forward, then lock.
    if (!io.stats(j).stuck) {
      // Without a completed gain phase there is no gravity model to feed forward.
      const Eigen::VectorXd poly =
          ok && J.gain.final_estimate.size() > 0
              ? Eigen::VectorXd(J.gain.final_estimate.tail(o.polynomial_degree + 1))
              : Eigen::VectorXd::Zero(1);
      const JointStats saved = io.stats(j);
      // The backlash probe comes straight from the gain phase (its move to the probe pose also
      // stops the joint) and ends at rest at mid-range, where the antagonism test holds it: one
      // move fewer than the other order.
      if (ok && o.backlash.load_ratio > 0.0) {
        io.set_phase(j + 1, "backlash", step, steps);
        J.reversal_distortion =
            reversal_probe(m, io, j, poly, J.gain.visited_min, J.gain.visited_max);
      } else {
        (void)move_to(m, io, j, 0.0, poly);
      }
      if (ok && o.antagonism.current_a > 0.0) {
        io.set_phase(j + 1, "antagonism", step, steps);
        J.tendon_failure = antagonism_test(m, io, j, poly);
        // A tendon that cannot pull makes the reversal statistic meaningless.
        if (!J.tendon_failure.empty()) J.reversal_distortion = kNan;
      }
      io.stats(j) = saved;
    }
    io.lock(j);
    ++step;
    {
      MaskGuard g;
      io.read(g.mask);
      J.lock_v = io.volts(j);
    }
    const JointStats& st = io.stats(j);
    if (!ok) {
      J.failure = st.abort_reason.empty() ? "the gain phase did not complete" : st.abort_reason;
      J.failure_cause = st.abort_cause == FailureCause::kNone ? FailureCause::kGainPhaseIncomplete
                                                              : st.abort_cause;
      J.failure_status = st.diverged ? JointStatus::kDiverged : JointStatus::kNotConverged;
      continue;
    }
    if (o.batch.refine) {
      if (!J.cosine.ok) {
        J.failure = "the cosine refinement found no gain inside the search interval";
        J.failure_cause = FailureCause::kGainNotFound;
        continue;
      }
      const double h = m.scaling[u].half_range_v;
      J.gain_deg_per_v = J.cosine.sign_alpha * J.cosine.rate_rad_per_unit / kRadPerDeg / h;
      J.gain_sd = J.cosine.rate_sd / kRadPerDeg / h;
    } else {
      if (!J.recovery.ok) {
        J.failure = J.recovery.reason;
        J.failure_cause = FailureCause::kGainNotFound;
        continue;
      }
      J.gain_deg_per_v = J.recovery.gain_deg_per_v;
    }
    J.phase1_ok = true;
  }

  if (io.stopped()) return interrupted();
  io.set_phase(0, "offset", step, steps);
  // Offsets together.
  std::vector<int> moving;
  for (int j : observable) {
    if (pj[static_cast<std::size_t>(j)].phase1_ok) moving.push_back(j);
  }
  std::vector<double> gains(static_cast<std::size_t>(n), 0.0);
  std::vector<double> init_offsets(static_cast<std::size_t>(n), 0.0);
  std::vector<bool> free(static_cast<std::size_t>(n), false);
  for (int j : moving) {
    const auto u = static_cast<std::size_t>(j);
    gains[u] = pj[u].gain_deg_per_v;
    free[u] = true;
  }
  // Initial offsets, proximal to distal: the CAD centre of mass direction of each joint's own
  // link, with the proximal joints at their (estimated) lock angles, must reproduce the phase of
  // the sweep's gravity torque; of the two mirror solutions the one whose mid-range angle is
  // nearer the kinematic zero is taken (the device's range is built around it).
  {
    ChainData cd;
    GravityRegressor a;
    for (int j : moving) {
      const auto u = static_cast<std::size_t>(j);
      const PerJoint& J = pj[u];
      double psi = 0.0;
      if (J.cosine.ok) {
        psi = J.cosine.phase_rad;
      } else if (J.recovery.ok) {
        // G(s) = R cos(k s - psi) has its maximum at k s = psi; a minimum sits half a turn away.
        const double k = std::abs(J.gain_deg_per_v) * kRadPerDeg * m.scaling[u].half_range_v;
        psi =
            k * J.recovery.extremum_s - (J.recovery.gain_deg_per_v >= 0.0 ? 0.0 : std::numbers::pi);
      }
      const double alpha_rad = J.gain_deg_per_v * kRadPerDeg;
      const double qc = m.scaling[u].center_v;
      Eigen::VectorXd theta(n);
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        theta(i) = (gains[ui] * pj[ui].lock_v + init_offsets[ui]) * kRadPerDeg;
      }
      double tc[2] = {0.0, 0.0};
      for (int branch = 0; branch < 2; ++branch) {
        theta(j) = branch == 0 ? 0.0 : std::numbers::pi / 2.0;
        forward_kinematics(m.chain, cd, theta);
        gravity_regressor(m.chain, cd, a);
        // Own-link term only (the first term of this joint).
        int term = 0;
        while (term < m.chain.terms && m.chain.term_joint[static_cast<std::size_t>(term)] != j) {
          ++term;
        }
        // A joint gravity loads has its own link's term (observable_joints() holds no other).
        GRAVITAS_DEMAND(term < m.chain.terms);
        tc[branch] = a(j, term);
      }
      const double chi = std::atan2(tc[1], tc[0]);
      double beta_pos = chi - psi - std::abs(alpha_rad) * qc;  // alpha > 0 branch
      double beta_neg = chi + std::numbers::pi + psi + std::abs(alpha_rad) * qc;  // alpha < 0
      const double centre_pos =
          std::remainder(std::abs(alpha_rad) * qc + beta_pos, 2 * std::numbers::pi);
      const double centre_neg =
          std::remainder(-std::abs(alpha_rad) * qc + beta_neg, 2 * std::numbers::pi);
      const bool negative = std::abs(centre_neg) < std::abs(centre_pos);
      gains[u] = (negative ? -1.0 : 1.0) * std::abs(J.gain_deg_per_v);
      pj[u].gain_deg_per_v = gains[u];
      init_offsets[u] =
          std::remainder(negative ? beta_neg : beta_pos, 2 * std::numbers::pi) / kRadPerDeg;
    }
  }
  OffsetFitInput fin;
  fin.chain = &m.chain;
  fin.scaling = m.scaling;
  fin.gain_deg_per_v = gains;
  fin.initial_offset_deg = init_offsets;
  fin.estimate_offset = free;
  fin.dt_s = dt;
  fin.block_s = o.batch.block_s;
  std::vector<const RecordedSegment*> segs;
  for (int j : moving) segs.push_back(&data.sweeps[static_cast<std::size_t>(j)]);
  OffsetFit final_fit;
  if (!moving.empty() && o.method == Method::kDefault) {
    final_fit = fit_offsets(fin, segs, o.batch.fit);
    if (final_fit.ok && moving.size() > 1 && o.pose_sweep.distal_pose_scaled != 0.0) {
      const PerJoint& first = pj[static_cast<std::size_t>(moving[0])];
      const PerJoint& next = pj[static_cast<std::size_t>(moving[1])];
      DriveTerms drive;
      if (first.cosine.ok) {
        drive = {first.cosine.inertia_n_m_s2, first.cosine.viscous_n_m_s, first.cosine.coulomb_n_m};
      }
      final_fit = fit_with_pose_sweep(m, data, io, fin, segs, final_fit, moving[0], moving[1],
                                      first.gain.final_estimate.tail(o.polynomial_degree + 1),
                                      next.gain.final_estimate.tail(o.polynomial_degree + 1), drive,
                                      step, steps);
      if (io.stopped()) return interrupted();
    }
    // Rows weighted by their joint's residual RMS: unweighted, the heavy proximal joints' model
    // error steered the light wrist joints' offsets (six-dof wrist pitch 0.027 -> 0.116 deg RMS
    // with the second pose, seeds 101-110; weighted 0.022).
    if (final_fit.ok) {
      fin.joint_weight.assign(static_cast<std::size_t>(n), 0.0);
      for (int j : moving) {
        const auto u = static_cast<std::size_t>(j);
        fin.joint_weight[u] = 1.0 / std::max(final_fit.residual_rms_n_m[u], kMinResidualN_m);
      }
      // From the unweighted solution, which is near: two Gauss-Newton steps instead of four.
      fin.initial_offset_deg = final_fit.offset_deg;
      fin.initial_torque_scale = final_fit.torque_scale;
      const OffsetFit weighted = fit_offsets(fin, segs, o.batch.fit);
      if (weighted.ok) final_fit = weighted;
    }
  } else if (!moving.empty()) {
    std::vector<double> coulomb(static_cast<std::size_t>(n), 0.0);
    for (int j : moving) {
      const auto& f = pj[static_cast<std::size_t>(j)].friction;
      coulomb[static_cast<std::size_t>(j)] = f.ok ? std::max(0.0, f.coulomb_n_m) : 0.0;
    }
    final_fit = run_paper_offset_phase(m, data, io, moving, gains, coulomb, result);
  }
  if (io.stopped()) return interrupted();
  // Both offset fits size their per-joint tables to the chain when they succeed; the verdicts
  // below index them by joint.
  GRAVITAS_DEMAND(!final_fit.ok ||
                  (final_fit.offset_deg.size() == static_cast<std::size_t>(n) &&
                   final_fit.offset_sd_deg.size() == static_cast<std::size_t>(n) &&
                   final_fit.offset_identifiable.size() == static_cast<std::size_t>(n)));
  // Assemble the per-joint results and verdicts.
  bool all_ok = true;
  for (int j = 0; j < n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    JointResult& jr = result.joints[u];
    const PerJoint& J = pj[u];
    jr.joint = j + 1;
    if (!m.unobservable_reason[u].empty()) {
      jr.status = JointStatus::kUnobservable;
      jr.cause = FailureCause::kStructurallyUnobservable;
      jr.reason = m.unobservable_reason[u];
      continue;
    }
    const JointStats& st = io.stats(j);
    const double h = m.scaling[u].half_range_v;
    if (J.friction.ok) {
      jr.coulomb_friction_n_m = J.friction.coulomb_n_m;
    } else if (J.cosine.ok) {
      jr.coulomb_friction_n_m = J.cosine.coulomb_n_m;
    }
    jr.max_current_fraction = st.max_current_fraction;
    jr.reversal_distortion = J.reversal_distortion;
    if (J.gain.final_estimate.size() > 0) {
      const Eigen::VectorXd poly = J.gain.final_estimate.tail(o.polynomial_degree + 1);
      jr.polynomial.assign(poly.data(), poly.data() + poly.size());
      jr.converged_after_s = J.gain.settled_after_s;
    }
    jr.gain_deg_per_v = J.gain_deg_per_v;
    const JointIntervalPrior* prior =
        m.interval_prior != nullptr && u < m.interval_prior->joints.size()
            ? &m.interval_prior->joints[u]
            : nullptr;
    if (std::isfinite(J.gain_sd) && J.cosine.ok) {
      jr.gain_se_deg_per_v = J.gain_sd;
      jr.gain_se_dof = std::max(1, J.cosine.blocks - 1);
      double half = student_t_975(jr.gain_se_dof) * J.gain_sd;
      // The prior is relative to |gain|: a gain of zero (no sensor response at all) keeps
      // the run's own interval.
      const double scale = std::abs(J.gain_deg_per_v);
      if (prior != nullptr && prior->gain.error_sd > 0.0 && std::isfinite(scale) && scale > 0.0) {
        half = scale * pooled_half_width(J.gain_sd / scale, jr.gain_se_dof, prior->gain.error_sd,
                                         prior->gain.se_scale, m.interval_prior->prior_dof);
      }
      jr.gain_ci95_deg_per_v = {J.gain_deg_per_v - half, J.gain_deg_per_v + half};
    }
    const double abs_rate =
        std::isfinite(J.gain_deg_per_v) ? std::abs(J.gain_deg_per_v) * kRadPerDeg * h : kNan;
    if (J.cosine.ok) {
      jr.gravity_moment_n_m = J.cosine.amplitude_n_m;
      jr.inertia_kg_m2 = J.cosine.inertia_n_m_s2 / abs_rate;
      jr.torque_residual_rms_n_m = J.cosine.residual_rms_n_m;
      jr.viscous_friction_n_m_s_per_rad = J.cosine.viscous_n_m_s / abs_rate;
    } else if (J.gain.final_estimate.size() > 0) {
      jr.gravity_moment_n_m = J.recovery.ok ? J.recovery.amplitude_n_m : kNan;
      jr.inertia_kg_m2 = J.gain.final_estimate(0) / abs_rate;
      jr.viscous_friction_n_m_s_per_rad = J.gain.final_estimate(1) / abs_rate;
      jr.torque_residual_rms_n_m = J.gain.prediction_rms_n_m;
    }
    if (final_fit.ok && J.phase1_ok) {
      jr.offset_deg = final_fit.offset_deg[u];
      if (u < final_fit.offset_split_deg.size())
        jr.offset_split_deg = final_fit.offset_split_deg[u];
      if (o.batch.refine && final_fit.blocks > 1) {
        const double t = student_t_975(std::max(1, final_fit.blocks - 1));
        // The run's own error: the block standard error and a model-error estimate from the
        // data, the offset's distance from the mean of its up-sweep and down-sweep fits (the
        // share of direction-dependent model error the unequal up and down weight leaves in the
        // joint fit). With the model's measured prior they enter in quadrature and are pooled
        // (interval_prior.hpp); without one (a model nobody measured) the interval is t times
        // the standard error plus twice the distance added linearly as a bias, which covered
        // every two-link and six-dof joint in at least 95 % of manufactured units but at 3-7
        // times the RMS error (docs/ESTIMATOR.md).
        const double distance = u < final_fit.offset_balance_shift_deg.size()
                                    ? std::abs(final_fit.offset_balance_shift_deg[u])
                                    : kNan;
        double half = t * final_fit.offset_sd_deg[u] + 2.0 * distance;
        jr.offset_se_deg = std::hypot(final_fit.offset_sd_deg[u], distance);
        jr.offset_se_dof = std::max(1, final_fit.blocks - 1);
        if (prior != nullptr && prior->offset.error_sd > 0.0 && std::isfinite(jr.offset_se_deg)) {
          half = pooled_half_width(jr.offset_se_deg, jr.offset_se_dof, prior->offset.error_sd,
                                   prior->offset.se_scale, m.interval_prior->prior_dof);
        }
        if (std::isfinite(half)) jr.offset_ci95_deg = {jr.offset_deg - half, jr.offset_deg + half};
      }
    }

    VerdictEvidence e;
    e.hardware_refusal = io.refusal(j);
    e.stuck = st.stuck;
    e.stuck_cause = st.abort_cause;
    e.stuck_reason = st.abort_reason;
    e.tendon_failure = J.tendon_failure;
    e.samples = st.samples;
    e.bad_samples = st.bad;
    e.current_saturated_samples = st.current_saturated;
    e.gain_phase_ok = J.phase1_ok;
    e.gain_phase_failure_status = J.failure_status;
    e.gain_phase_failure_cause = J.failure_cause;
    e.gain_phase_failure = J.failure;
    e.gravity_moment_n_m = jr.gravity_moment_n_m;
    e.max_torque_n_m = m.max_torque_n_m[u];
    e.gain_settled = !std::isnan(J.gain.converged_at_s);
    e.gain_attempts = J.gain_attempts;
    e.offset_fit_ok = final_fit.ok;
    e.offset_fit_reason = final_fit.reason;
    e.offset_identifiable = final_fit.ok && final_fit.offset_identifiable[u];
    e.gain_deg_per_v = J.gain_deg_per_v;
    e.gain_sd_deg_per_v = J.gain_sd;
    e.torque_residual_rms_n_m = jr.torque_residual_rms_n_m;
    e.adaptive_gain_available = J.recovery.ok;
    e.adaptive_gain_deg_per_v = J.recovery.gain_deg_per_v;
    Verdict verdict = decide_verdict(e, o);
    jr.status = verdict.status;
    jr.cause = verdict.cause;
    jr.reason = std::move(verdict.reason);
    if (jr.status != JointStatus::kConverged && jr.status != JointStatus::kUnobservable) {
      all_ok = false;
    }
  }
  if (final_fit.ok &&
      final_fit.first_moment_kg_m.size() == static_cast<std::size_t>(m.chain.terms)) {
    for (int c = 0; c < m.chain.terms; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      GravityTerm term;
      term.joint = m.chain.term_joint[uc] + 1;
      term.direction = {m.chain.term_direction[uc].x(), m.chain.term_direction[uc].y(),
                        m.chain.term_direction[uc].z()};
      term.first_moment_kg_m = final_fit.first_moment_kg_m[uc];
      result.gravity_model.push_back(term);
    }
  }
  result.status = all_ok ? "ok" : "failed";
  result.sim_time_s = io.sim_time_s;
  io.set_phase(0, "done", steps, steps);
  return result;
}

CalibrationResult calibrate(plant::HardwareInterface& hardware, const CalibrationOptions& options,
                            const std::stop_token& stop, CalibrationObserver* observer) {
  const CalibrationModel model = make_calibration_model(hardware.description(), options);
  CalibrationData data;
  return calibrate(model, data, hardware, stop, observer);
}

}  // namespace gravitas::estimator
