// Admission of command requests: per-client and unauthenticated rate limits over bounded
// per-client state, where untrusted clients never displace a trusted one.

#include "daemon/dds/command_gate.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gravitas::daemon::dds {
namespace {

using std::chrono::milliseconds;

int admitted(CommandGate& gate, const std::string& client, bool authenticated, int requests,
             CommandGate::Clock::time_point now) {
  int count = 0;
  for (int i = 0; i < requests; ++i) {
    count += gate.admit(client, authenticated, now) == Admission::kAdmit ? 1 : 0;
  }
  return count;
}

TEST(CommandGate, EachClientHasItsOwnRateLimit) {
  CommandGate gate;
  const auto t0 = CommandGate::Clock::now();
  EXPECT_EQ(admitted(gate, "a", true, 100, t0), 40);  // the burst
  EXPECT_EQ(gate.admit("a", true, t0), Admission::kClientRateLimit);
  EXPECT_EQ(admitted(gate, "b", true, 10, t0), 10);  // another client is not affected
  EXPECT_EQ(admitted(gate, "a", true, 100, t0 + milliseconds(500)), 10);  // 20 per second
}

TEST(CommandGate, UnauthenticatedRequestsShareOneLimit) {
  CommandGate gate;
  const auto t0 = CommandGate::Clock::now();
  int unauthenticated = 0;
  for (int i = 0; i < 1000; ++i) {
    unauthenticated += admitted(gate, "flood-" + std::to_string(i), false, 1, t0);
  }
  EXPECT_EQ(unauthenticated, 20);
  EXPECT_EQ(gate.admit("flood-1000", false, t0), Admission::kUnauthenticatedRateLimit);
  // A client with the token is admitted through the flood.
  EXPECT_EQ(admitted(gate, "legit", true, 5, t0), 5);
}

TEST(CommandGate, UntrustedClientsNeverEvictATrustedOne) {
  CommandGateLimits limits;
  limits.max_clients = 8;
  CommandGate gate(limits);
  const auto t0 = CommandGate::Clock::now();
  ASSERT_EQ(admitted(gate, "legit", true, 40, t0), 40);  // its burst spent
  for (int i = 0; i < 500; ++i) {
    (void)gate.admit("flood-" + std::to_string(i), false, t0 + milliseconds(i));
  }
  EXPECT_LE(gate.clients(), 8U);
  EXPECT_TRUE(gate.trusted("legit"));
  // Its state was kept, not reset: the spent burst refills at its rate only.
  EXPECT_EQ(admitted(gate, "legit", true, 100, t0 + milliseconds(1000)), 20);

  // Trusted clients fill the table: an untrusted one is not tracked, a trusted one replaces the
  // least recently seen trusted client.
  for (int i = 0; i < 8; ++i) {
    (void)gate.admit("trusted-" + std::to_string(i), true, t0 + milliseconds(2000 + i));
  }
  EXPECT_EQ(gate.clients(), 8U);
  (void)gate.admit("stranger", false, t0 + milliseconds(3000));
  EXPECT_FALSE(gate.trusted("stranger"));
  EXPECT_EQ(gate.clients(), 8U);
  EXPECT_TRUE(gate.trusted("trusted-0"));
  (void)gate.admit("trusted-8", true, t0 + milliseconds(3001));
  EXPECT_FALSE(gate.trusted("trusted-0"));
  EXPECT_TRUE(gate.trusted("trusted-8"));
}

TEST(CommandGate, BadLimitsAreRefused) {
  CommandGateLimits limits;
  limits.max_clients = 0;
  EXPECT_THROW(CommandGate{limits}, std::invalid_argument);
}

// Lines about single requests: 10 at once, then 1 a second; the count of those left out goes
// with the next line written.
TEST(LineBudget, BoundsRequestLinesAndCountsTheRest) {
  const auto t0 = RateBucket::Clock::now();
  LineBudget budget(t0);
  int written = 0;
  for (int i = 0; i < 1000; ++i) {
    if (const auto suppressed = budget.take(t0)) {
      EXPECT_EQ(*suppressed, 0U);
      ++written;
    }
  }
  EXPECT_EQ(written, 10);
  EXPECT_EQ(budget.suppressed(), 990U);
  EXPECT_FALSE(budget.take(t0 + milliseconds(500)));
  const auto next = budget.take(t0 + milliseconds(1000));
  ASSERT_TRUE(next);
  EXPECT_EQ(*next, 991U);
  EXPECT_EQ(budget.suppressed(), 0U);
  // The count at stop: whatever was left out since the last line.
  EXPECT_FALSE(budget.take(t0 + milliseconds(1000)));
  EXPECT_EQ(budget.take_suppressed(), 1U);
  EXPECT_EQ(budget.suppressed(), 0U);
}

}  // namespace
}  // namespace gravitas::daemon::dds
