// gravitasd, first stage: a short simulated run of the default device that prints what it did.
// It drives every joint through a PD triangle-wave excitation in sensor volts (the kind of motion
// a calibration uses) and reports what the sensors and the transmission saw.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"

namespace {

double triangle(double t_s, double period_s) {
  const double phase = std::fmod(t_s / period_s, 1.0);
  return phase < 0.5 ? 4.0 * phase - 1.0 : 3.0 - 4.0 * phase;
}

int run(const std::string& device, double duration_s, std::uint64_t seed) {
  using namespace gravitas::plant;
  SimulatedHand hand(load_device(device), seed);
  const DeviceDescription& d = hand.description();
  const int n = hand.joint_count();
  JointVector v_min = JointVector::Constant(n, 1e9), v_max = JointVector::Constant(n, -1e9);
  JointVector peak_tension = JointVector::Zero(n);
  SensorReading r;
  MotorCommand command;
  JointVector torque(n);
  const auto steps = static_cast<long>(duration_s / hand.period_s());
  const auto wall_start = std::chrono::steady_clock::now();
  long saturated = 0;
  for (long k = 0; k < steps; ++k) {
    hand.read(r);
    const double t = r.time_s;
    for (int j = 0; j < n; ++j) {
      const JointDescription& jd = d.joints[static_cast<std::size_t>(j)];
      const double mid = 0.5 * (jd.limit_min_v + jd.limit_max_v);
      const double half = 0.4 * (jd.limit_max_v - jd.limit_min_v);
      const double ramp = std::min(1.0, t / 2.0);  // soft start
      const double target = mid + ramp * half * triangle(t, 4.0 + j);
      const double max_torque = max_joint_torque_n_m(d, j);
      torque(j) = std::clamp(
          0.4 * max_torque * (target - r.position_v(j)) - 0.01 * max_torque * r.velocity_v_per_s(j),
          -0.9 * max_torque, 0.9 * max_torque);
      v_min(j) = std::min(v_min(j), r.position_v(j));
      v_max(j) = std::max(v_max(j), r.position_v(j));
      if (r.position_status[static_cast<std::size_t>(j)] != ChannelStatus::kOk) ++saturated;
    }
    currents_for_torque(d, torque, command);
    hand.write(command);
    const PlantState& s = hand.state();
    for (int j = 0; j < n; ++j) {
      peak_tension(j) = std::max({peak_tension(j), s.tension_a_n(j), s.tension_b_n(j)});
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "gravitasd: simulated %s (seed %llu) for %.1f s (%ld samples at %.0f Hz) in %.3f s "
      "wall (%.0fx real time)\n",
      d.name.c_str(), static_cast<unsigned long long>(seed), hand.state().time_s, steps,
      1.0 / hand.period_s(), wall_s, hand.state().time_s / wall_s);
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    std::printf(
        "  joint %d %-14s sensor %+6.3f .. %+6.3f V   true angle now %+8.3f deg   "
        "peak tendon tension %6.2f N\n",
        j + 1, d.joints[i].name.c_str(), v_min(j), v_max(j),
        hand.state().theta_rad(j) * 180.0 / M_PI, peak_tension(j));
  }
  std::printf("  non-ok ADC samples: %ld\n", saturated);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string device = "two-link";
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--device" && i + 1 < argc) {
      device = argv[++i];
    } else if (arg == "--seconds" && i + 1 < argc) {
      duration_s = std::stod(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: gravitasd [--device two-link|six-dof|FILE] [--seconds S] "
                   "[--seed N]\n");
      return 2;
    }
  }
  try {
    return run(device, duration_s, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gravitasd: %s\n", e.what());
    return 1;
  }
}
