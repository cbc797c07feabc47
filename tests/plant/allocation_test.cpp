// write() runs inside the daemon's 1 kHz loop and must not touch the heap. The global operator
// new of this test binary counts its calls (it allocates as usual); the tests around write() and
// read() expect none.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// GCC 12 reads free() in a replacement delete as a mismatch with new once it inlines the two.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace gravitas::plant {
namespace {

TEST(Allocation, WriteAndReadDoNotAllocate) {
  for (const char* device : {"two-link", "six-dof"}) {
    SCOPED_TRACE(device);
    const long at_start = g_allocations.load();
    SimulatedHand hand(load_device(device), 3);
    ASSERT_GT(g_allocations.load(), at_start) << "the counter sees construction allocate";
    const int n = hand.joint_count();
    hand.inject({FaultKind::kTendonSlack, 0, 1.0, FaultProfile::kStep, 0.0, 0.0});
    hand.inject({FaultKind::kTendonBreak, n - 1, 0.0, FaultProfile::kStep, 0.05, 0.0});
    MotorCommand command;
    SensorReading reading;
    JointVector torque = JointVector::Zero(n);
    currents_for_torque(hand.description(), torque, command);
    hand.write(command);
    hand.read(reading);
    const long before = g_allocations.load();
    for (int step = 0; step < 200; ++step) {
      if (step == 50) hand.lock(n - 1);
      if (step == 150) hand.unlock(n - 1);
      for (int j = 0; j < n; ++j) torque(j) = 0.1 * std::sin(0.05 * step + j);
      currents_for_torque(hand.description(), torque, command);
      ASSERT_EQ(hand.write(command), ReturnType::kOk);
      ASSERT_EQ(hand.read(reading), ReturnType::kOk);
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
  }
}

}  // namespace
}  // namespace gravitas::plant
