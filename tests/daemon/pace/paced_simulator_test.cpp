// PacedHardware around the simulator for about two seconds of wall time. The assertions are
// properties of absolute-deadline pacing that hold on a loaded machine (never faster than the
// grid, no drift, consistent figures), not performance thresholds.

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>

#include "daemon/pace/paced_hardware.hpp"
#include "daemon/pace/paced_run.hpp"
#include "daemon/pace/realtime_thread.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"

namespace gravitas::daemon::pace {
namespace {

constexpr int kSamples = 2000;  // 2 s at 1 kHz

// A read-compute-write loop like the estimator's, holding the joints with small currents.
PaceFigures run_loop(plant::HardwareInterface& hardware) {
  plant::SensorReading reading;
  plant::MotorCommand command;
  command.current_a_amp = plant::JointVector::Constant(hardware.joint_count(), 0.1);
  command.current_b_amp = plant::JointVector::Constant(hardware.joint_count(), 0.1);
  for (int k = 0; k < kSamples; ++k) {
    if (hardware.read(reading) != plant::ReturnType::kOk ||
        hardware.write(command) != plant::ReturnType::kOk) {
      throw std::runtime_error("the simulator refused a call");
    }
  }
  return static_cast<PacedHardware&>(hardware).figures();
}

TEST(PacedSimulator, FollowsTheWallClockGridWithoutDrift) {
  plant::SimulatedHand hand(plant::load_device("two-link"), 7);
  PacedHardware paced(hand, 200e-6);
  PaceFigures f;
  const std::int64_t begin = monotonic_ns();
  const RealtimeGrant grant = run_on_realtime_thread(80, [&] { f = run_loop(paced); });
  const double wall_s = static_cast<double>(monotonic_ns() - begin) * 1e-9;
  // Printed so that a run states its figures (docs/REALTIME.md quotes them).
  std::printf(
      "paced two-link, %d samples: fifo %s, memory locked %s; misses %lld of %lld periods, "
      "jitter p50 %.1f us p99 %.1f us max %.1f us, worst read-to-write %.1f us, elapsed %.4f s\n",
      kSamples, grant.fifo ? "yes" : "no", grant.memory_locked ? "yes" : "no",
      static_cast<long long>(f.misses), static_cast<long long>(f.periods), f.jitter_p50_s * 1e6,
      f.jitter_p99_s * 1e6, f.jitter_max_s * 1e6, f.worst_latency_s * 1e6, f.elapsed_s);
  if (!grant.fifo) {
    EXPECT_FALSE(grant.warning.empty()) << "a refused SCHED_FIFO must say why";
  }

  EXPECT_EQ(f.writes, kSamples);
  // Every deadline is met by a write or skipped, and a skipped one is a miss.
  EXPECT_GE(f.periods, f.writes - 1);
  EXPECT_GE(f.misses, f.periods - (f.writes - 1));
  EXPECT_LE(f.misses, f.periods);
  // Never faster than the grid: the last write is at or after deadline number `periods`.
  const double nominal_s = static_cast<double>(f.periods) * 1e-3;
  EXPECT_GE(f.elapsed_s, nominal_s - 1e-9);
  // No drift: it ends less than one period after its grid point. A wake-up later than that
  // skips deadlines and counts them in `periods`, so this holds on a loaded machine too.
  EXPECT_LT(f.elapsed_s, nominal_s + 1e-3 + 1e-9);
  EXPECT_GE(wall_s, (kSamples - 1) * 1e-3);
  // The device saw one period per write: its time is sample-exact whatever the wall clock did.
  plant::SensorReading reading;
  ASSERT_EQ(hand.read(reading), plant::ReturnType::kOk);
  EXPECT_NEAR(reading.time_s, kSamples * 1e-3, 1e-9);

  EXPECT_LE(f.jitter_p50_s, f.jitter_p99_s);
  EXPECT_LE(f.jitter_p99_s, f.jitter_max_s);
  EXPECT_GT(f.worst_latency_s, 0.0);
  EXPECT_LT(f.worst_latency_s, f.elapsed_s);
}

TEST(PacedRun, TooManyMissesAbandonTheCycleWithItsFigures) {
  PaceSettings settings;
  settings.max_miss_fraction = 0.01;
  PaceFigures f;
  f.periods = 1000;
  f.misses = 10;
  f.braked_misses = 500;  // braked stalls do not count towards the limit
  EXPECT_FALSE(abandon_reason(f, settings).has_value());
  f.misses = 11;
  const auto why = abandon_reason(f, settings);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("missed 11 of 1000 deadlines (1.1 %"), std::string::npos) << *why;
  EXPECT_NE(why->find("daemon.pace_max_miss_fraction 1 %"), std::string::npos) << *why;
  PacedRun run{f, RealtimeGrant{}};
  run.figures.jitter_p99_s = 85e-6;
  run.figures.jitter_max_s = 1.3e-3;
  EXPECT_EQ(describe(run),
            "misses 11 of 1000 periods (1.1 %) and 500 braked, jitter p50 0.0 us p99 85.0 us max "
            "1.30 ms, worst read-to-write 0.0 us, normal priority");
}

TEST(PacedSimulator, ExceptionsOfTheLoopReachTheCaller) {
  EXPECT_THROW(run_on_realtime_thread(80, [] { throw std::runtime_error("boom"); }),
               std::runtime_error);
}

}  // namespace
}  // namespace gravitas::daemon::pace
