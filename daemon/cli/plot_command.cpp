#include "daemon/cli/plot_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/gnuplot_runner.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/time_parse.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/trace_names.hpp"

namespace gravitas::daemon::cli {

namespace {

struct DriftPlotOptions {
  std::string db;
  std::string device;
  int joint = 0;
  std::string parameter = "gain";
  std::string since;
  std::string until;
  int baseline = 20;
  double threshold = 3.0;
  std::string out;
};

struct ConvergencePlotOptions {
  std::string db;
  std::int64_t cycle = 0;
  int joint = 0;
  std::string phase;
  std::string out;
};

std::string number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// The single device to plot: the one asked for, or the only one stored.
std::string pick_device(const store::HistoryReader& store, const std::string& requested) {
  if (!requested.empty()) {
    require_known_device(store, requested);
    return requested;
  }
  const auto devices = store.devices();
  if (devices.size() == 1) {
    return devices.front().device_id;
  }
  std::string known;
  for (const auto& device : devices) {
    known += (known.empty() ? "" : ", ") + device.device_id;
  }
  throw std::invalid_argument(devices.empty() ? "the history holds no devices yet"
                                              : "several devices are stored (" + known +
                                                    "): choose one with --device");
}

// The y axis of a drift plot: the parameter's name and unit.
std::string axis_label(store::DriftParameter parameter) {
  switch (parameter) {
    case store::DriftParameter::kGain:
      return "sensor gain [deg/V]";
    case store::DriftParameter::kOffset:
      return "sensor offset [deg]";
    case store::DriftParameter::kGravityMoment:
      return "gravity moment [N m]";
    case store::DriftParameter::kInertia:
      return "inertia [kg m^2]";
    case store::DriftParameter::kCoulomb:
      return "Coulomb friction [N m]";
    case store::DriftParameter::kViscous:
      return "viscous friction [N m s/rad]";
    case store::DriftParameter::kResidual:
      return "torque residual RMS [N m]";
  }
  return std::string(store::drift_parameter_field(parameter));
}

// The x axis of a drift plot: tic format and words for the span shown (gnuplot's time
// specifiers; its times are UTC). Within a day the tics are times of day and the words name
// the date; within a week day and time; beyond that dates.
std::pair<std::string, std::string> time_axis(double first_unix_s, double last_unix_s) {
  const double span_s = last_unix_s - first_unix_s;
  if (span_s <= 86400.0) {
    const std::string first = iso_utc(first_unix_s).substr(0, 10);
    const std::string last = iso_utc(last_unix_s).substr(0, 10);
    return {"%H:%M", "time of day, UTC (" + first + (last == first ? "" : " to " + last) + ")"};
  }
  if (span_s <= 7 * 86400.0) {
    return {"%m-%d %H:%M", "date and time, UTC (" + iso_utc(first_unix_s).substr(0, 4) + ")"};
  }
  return {"%Y-%m-%d", "date, UTC"};
}

void run_drift_plot(const DriftPlotOptions& options) {
  (void)picture_format(options.out);
  const double now = now_unix_s();
  const auto parameter = store::parse_drift_parameter(options.parameter);
  const auto store = open_history(options.db);
  const auto device = pick_device(store, options.device);
  const auto since = optional_time(options.since, now);
  const auto until = optional_time(options.until, now);

  ScratchDirectory scratch;
  std::ofstream estimates(scratch.file("estimates.dat"));
  std::ofstream failures(scratch.file("failures.dat"));
  std::size_t estimate_count = 0;
  std::size_t failure_count = 0;
  bool has_interval = false;
  double lowest = estimator::kNotAvailable;
  double highest = estimator::kNotAvailable;
  double first_unix_s = estimator::kNotAvailable;
  double last_unix_s = estimator::kNotAvailable;
  store.for_each_history_row(
      {.device_id = device, .joint = options.joint, .since_unix_s = since, .until_unix_s = until},
      [&](const store::HistoryRow& row) {
        const auto& r = row.result;
        first_unix_s = std::isfinite(first_unix_s) ? first_unix_s : row.started_unix_s;
        last_unix_s = row.started_unix_s;  // rows come oldest first
        if (r.status != estimator::JointStatus::kConverged) {
          failures << number(row.started_unix_s) << '\n';
          ++failure_count;
          return;
        }
        double value = estimator::kNotAvailable;
        estimator::Interval interval{estimator::kNotAvailable, estimator::kNotAvailable};
        switch (parameter) {
          case store::DriftParameter::kGain:
            value = r.gain_deg_per_v;
            interval = r.gain_ci95_deg_per_v;
            break;
          case store::DriftParameter::kOffset:
            value = r.offset_deg;
            interval = r.offset_ci95_deg;
            break;
          case store::DriftParameter::kGravityMoment:
            value = r.gravity_moment_n_m;
            break;
          case store::DriftParameter::kInertia:
            value = r.inertia_kg_m2;
            break;
          case store::DriftParameter::kCoulomb:
            value = r.coulomb_friction_n_m;
            break;
          case store::DriftParameter::kViscous:
            value = r.viscous_friction_n_m_s_per_rad;
            break;
          case store::DriftParameter::kResidual:
            value = r.torque_residual_rms_n_m;
            break;
        }
        if (!std::isfinite(value)) {
          return;
        }
        const bool band = std::isfinite(interval[0]) && std::isfinite(interval[1]);
        const double low = band ? std::min(value, interval[0]) : value;
        const double high = band ? std::max(value, interval[1]) : value;
        lowest = std::isfinite(lowest) ? std::min(lowest, low) : low;
        highest = std::isfinite(highest) ? std::max(highest, high) : high;
        has_interval = has_interval || band;
        estimates << number(row.started_unix_s) << ' ' << number(value) << ' '
                  << (band ? number(interval[0]) : number(value)) << ' '
                  << (band ? number(interval[1]) : number(value)) << '\n';
        ++estimate_count;
      });
  estimates.close();
  failures.close();
  if (estimate_count == 0) {
    throw std::invalid_argument("no converged " + options.parameter + " results for device " +
                                device + " joint " + std::to_string(options.joint) +
                                " in the chosen time range: nothing to plot");
  }
  store::DriftRequest request{.device_id = device,
                              .joint = options.joint,
                              .parameters = {parameter},
                              .since_unix_s = since,
                              .until_unix_s = until,
                              .settings = {}};
  request.settings.baseline_cycles = options.baseline;
  request.settings.threshold_sigma = options.threshold;
  const auto trends = store.drift(request);
  const auto faults = store.faults({.device_id = device, .joint = options.joint});

  const std::string label = axis_label(parameter);
  // The span's words go in the title: an x label would sit on the key below the plot.
  const auto [tic_format, span] = time_axis(first_unix_s, last_unix_s);
  std::ostringstream body;
  body << "set title "
       << gnuplot_quote(device + " joint " + std::to_string(options.joint) + ": " + label +
                        " over time; " + span)
       << " noenhanced\n"
       << "set ylabel " << gnuplot_quote(label) << " noenhanced\n"
       << "set format x " << gnuplot_quote(tic_format)
       << " timedate\nset xtics rotate by -30\nset rmargin 8\n"
       << "set grid\nset key outside bottom center horizontal noenhanced\n";
  for (const auto& fault : faults) {
    const std::string colour = fault.severity == store::Severity::kError ? "#d62728" : "#ff7f0e";
    body << "set arrow from " << number(fault.opened_unix_s) << ", graph 0 to "
         << number(fault.opened_unix_s) << ", graph 1 nohead lw 1.5 lc rgb '" << colour
         << "' front\n"
         << "set label "
         << gnuplot_quote(fault.kind + " " + std::string(store::severity_name(fault.severity)))
         << " at " << number(fault.opened_unix_s) << ", graph 0.98 rotate by 90 right offset "
         << "-0.8,0 textcolor rgb '" << colour << "' noenhanced front\n";
    if (fault.cleared_unix_s) {
      body << "set arrow from " << number(*fault.cleared_unix_s) << ", graph 0 to "
           << number(*fault.cleared_unix_s)
           << ", graph 1 nohead dt 2 lw 1.2 lc rgb '#2ca02c' front\n";
    }
  }
  std::vector<std::string> plots;
  if (has_interval) {
    plots.push_back(
        "'estimates.dat' using 1:3:4 with filledcurves lc rgb '#9ecae1' fs "
        "transparent solid 0.5 title '95 % interval'");
  }
  // Thousands of cycles read better as a cloud of dots than as a zig-zag line.
  plots.push_back(estimate_count > 1500
                      ? "'estimates.dat' using 1:2 with points pt 7 ps 0.15 lc rgb '#1f77b4' "
                        "title 'estimate'"
                      : "'estimates.dat' using 1:2 with linespoints pt 7 ps 0.4 lc rgb '#1f77b4' "
                        "title 'estimate'");
  if (!trends.empty() && std::isfinite(trends.front().baseline)) {
    const auto& trend = trends.front();
    plots.push_back(
        number(trend.baseline) + " with lines dt 2 lw 1.5 lc rgb '#2ca02c' title " +
        gnuplot_quote("baseline (first " + std::to_string(trend.baseline_count) + " cycles)"));
    if (std::isfinite(trend.noise)) {
      const double band = options.threshold * trend.noise;
      plots.push_back(number(trend.baseline + band) + " with lines dt 3 lc rgb '#7f7f7f' title " +
                      gnuplot_quote("drift threshold for the mean of " +
                                    std::to_string(trend.recent_count) + " cycles"));
      plots.push_back(number(trend.baseline - band) + " with lines dt 3 lc rgb '#7f7f7f' notitle");
    }
    if (trend.drift_onset_unix_s) {
      body << "set arrow from " << number(*trend.drift_onset_unix_s) << ", graph 0 to "
           << number(*trend.drift_onset_unix_s)
           << ", graph 1 nohead dt 4 lw 2 lc rgb '#9467bd' front\n"
           << "set label 'drift onset' at " << number(*trend.drift_onset_unix_s)
           << ", graph 0.02 left offset 0.5,0 textcolor rgb '#9467bd' front\n";
    }
  }
  if (failure_count > 0) {
    // Along the bottom edge, below every estimate, so they hide nothing.
    const double range = highest - lowest;
    const double at = lowest - (range > 0.0 ? 0.04 * range : 1e-3 * std::abs(lowest) + 1e-9);
    plots.push_back("'failures.dat' using 1:(" + number(at) +
                    ") with points pt 2 ps 0.6 lc rgb '#d62728' title 'not converged'");
  }
  body << "cd " << gnuplot_quote(scratch.file("").string()) << "\nplot ";
  for (std::size_t i = 0; i < plots.size(); ++i) {
    body << (i == 0 ? "" : ", \\\n     ") << plots[i];
  }
  body << '\n';
  render_with_gnuplot(body.str(), std::filesystem::absolute(options.out), scratch);
  std::cerr << "gravitas plot: wrote " << options.out << " (" << estimate_count << " cycles)\n";
}

void run_convergence_plot(const ConvergencePlotOptions& options) {
  (void)picture_format(options.out);
  const auto store = open_history(options.db);
  const auto cycle = store.cycle(options.cycle, true);
  if (!cycle) {
    throw std::invalid_argument("no cycle " + std::to_string(options.cycle) + " in " +
                                store.path().string());
  }
  if (cycle->trace_dropped) {
    throw std::invalid_argument("the trace of cycle " + std::to_string(options.cycle) +
                                " was removed by the retention policy; only its results remain");
  }
  const auto& trace = cycle->result.trace;
  if (trace.empty()) {
    throw std::invalid_argument("cycle " + std::to_string(options.cycle) + " has no stored trace");
  }
  std::set<std::pair<int, std::string>> series;
  for (const auto& point : trace) {
    series.insert({point.joint, point.phase});
  }
  const auto matches = [&](const std::pair<int, std::string>& s) {
    return (options.joint == 0 || s.first == options.joint) &&
           (options.phase.empty() || s.second == options.phase);
  };
  // Default: the gain phase (the paper's Figure 1) of the requested or first joint.
  std::optional<std::pair<int, std::string>> chosen;
  for (const auto& s : series) {
    if (matches(s) && (options.phase.empty() ? s.second == "gain" : true)) {
      chosen = s;
      break;
    }
  }
  if (!chosen) {
    for (const auto& s : series) {
      if (matches(s)) {
        chosen = s;
        break;
      }
    }
  }
  if (!chosen) {
    std::string available;
    for (const auto& s : series) {
      available += (available.empty() ? "" : ", ") + s.second + " joint " + std::to_string(s.first);
    }
    throw std::invalid_argument("cycle " + std::to_string(options.cycle) +
                                " has no trace for that joint/phase (it has: " + available + ")");
  }
  ScratchDirectory scratch;
  std::ofstream data(scratch.file("trace.dat"));
  std::size_t width = 0;
  std::size_t points = 0;
  double first_time = estimator::kNotAvailable;
  for (const auto& point : trace) {
    if (point.joint != chosen->first || point.phase != chosen->second) {
      continue;
    }
    if (points == 0) {
      first_time = point.time_s;
    }
    width = std::max(width, point.parameters.size());
    data << number(point.time_s);
    for (const double value : point.parameters) {
      data << ' ' << (std::isfinite(value) ? number(value) : std::string("NaN"));
    }
    data << '\n';
    ++points;
  }
  data.close();
  if (width == 0) {
    throw std::invalid_argument("the chosen trace holds no parameter values");
  }
  std::ostringstream body;
  body << "set title "
       << gnuplot_quote("cycle " + std::to_string(cycle->id) + " (" + cycle->result.device + ", " +
                        iso_time(cycle->started_unix_s) + "): joint " +
                        std::to_string(chosen->first) + " " + chosen->second +
                        " phase, parameter estimates")
       << " noenhanced\n"
       << "set xlabel 'simulated time since the phase began [s]'\n"
       << "set ylabel 'adaptive estimate (scaled units)'\nset grid\n"
       << "set key outside right top noenhanced\nset datafile missing 'NaN'\n";
  for (const auto& joint : cycle->result.joints) {
    if (joint.joint == chosen->first && chosen->second == "gain" &&
        std::isfinite(joint.converged_after_s)) {
      const double at = first_time + joint.converged_after_s;
      body << "set arrow from " << number(at) << ", graph 0 to " << number(at)
           << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#2ca02c' front\n"
           << "set label 'converged' at " << number(at)
           << ", graph 0.97 left offset 0.5,0 textcolor rgb '#2ca02c' front\n";
    }
  }
  const auto names = report::trace_parameter_names(cycle->result.method, chosen->second, width);
  body << "cd " << gnuplot_quote(scratch.file("").string()) << "\nplot ";
  for (std::size_t i = 0; i < width; ++i) {
    body << (i == 0 ? "'trace.dat'" : ", \\\n     ''") << " using 1:" << i + 2
         << " with lines lw 1.5 title " << gnuplot_quote(names[i]);
  }
  body << '\n';
  render_with_gnuplot(body.str(), std::filesystem::absolute(options.out), scratch);
  std::cerr << "gravitas plot: wrote " << options.out << " (" << points << " trace points)\n";
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto* plot = app.add_subcommand("plot",
                                  "Pictures: a parameter's drift over time, or the "
                                  "convergence of one cycle's estimates (Figure 1)");
  plot->require_subcommand(1);

  auto drift = std::make_shared<DriftPlotOptions>();
  auto* drift_command = plot->add_subcommand(
      "drift",
      "A parameter over time with its 95 % band, the baseline and noise band, fault events "
      "and the drift onset");
  add_database_option(*drift_command, drift->db);
  drift_command->add_option("--device", drift->device,
                            "Device id (needed when several are stored)");
  drift_command->add_option("--joint", drift->joint, "Joint (1-based)")
      ->required()
      ->check(program::at_least(1));
  drift_command
      ->add_option("--param", drift->parameter,
                   "gain, offset, gravity_moment, inertia, coulomb, viscous or residual")
      ->check(CLI::IsMember(
          {"gain", "offset", "gravity_moment", "inertia", "coulomb", "viscous", "residual"}))
      ->capture_default_str();
  add_time_options(*drift_command, drift->since, drift->until);
  drift_command->add_option("--baseline", drift->baseline, "Cycles in the baseline")
      ->check(program::at_least(1))
      ->capture_default_str();
  drift_command->add_option("--threshold", drift->threshold, "Noise band, in standard deviations")
      ->check(program::greater_than_zero())
      ->capture_default_str();
  drift_command->add_option("--out", drift->out, "Picture to write: FILE.svg or FILE.png")
      ->required();
  drift_command->callback([drift] { run_drift_plot(*drift); });

  auto convergence = std::make_shared<ConvergencePlotOptions>();
  auto* convergence_command = plot->add_subcommand(
      "convergence", "The parameter estimates of one cycle over simulated time (Figure 1)");
  convergence_command->add_option("CYCLE", convergence->cycle, "Cycle number")
      ->required()
      ->check(program::at_least(1));
  add_database_option(*convergence_command, convergence->db);
  convergence_command
      ->add_option("--joint", convergence->joint, "Joint (default: the first with a trace)")
      ->check(program::at_least(1));
  convergence_command->add_option("--phase", convergence->phase,
                                  "friction, gain or offset (default: gain)");
  convergence_command->add_option("--out", convergence->out, "Picture: FILE.svg or FILE.png")
      ->required();
  convergence_command->callback([convergence] { run_convergence_plot(*convergence); });
}

}  // namespace gravitas::daemon::cli
