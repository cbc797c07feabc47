// The service's main loop against a runner whose cycles throw: the exception used to be re-thrown
// on the main thread and end the daemon (exit 2), taking the healthy device with it. Now it is
// that device's ERROR, published on its joints, and the other device completes its cycles. Real
// Fast DDS on loopback (its own domain); the store is a counting stand-in.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/dds/participant.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "daemon/service/config.hpp"
#include "daemon/service/service.hpp"
#include "daemon/service/signals.hpp"
#include "daemon/service/synthetic_cycle_runner.hpp"

namespace gravitas::daemon::service {
namespace {

using std::chrono::milliseconds;

class ThrowingRunner final : public CycleRunner {
 public:
  std::optional<estimator::CalibrationResult> run(std::uint64_t /*cycle*/,
                                                  const std::stop_token& /*stop*/,
                                                  const ProgressFn& /*progress*/) override {
    // What the estimator said of a zero gravity vector: the model's name, not the device's.
    throw std::invalid_argument("device 'two-link': gravity vector is not valid");
  }
  std::string inject_fault(const plant::FaultSpec& /*fault*/) override { return "no"; }
  void clear_faults() override {}
};

class CountingSink final : public CycleSink {
 public:
  explicit CountingSink(std::vector<std::string>& stored) : stored_(stored) {}
  bool store(const CompletedCycle& cycle) override {
    stored_.push_back(cycle.device->id);
    return true;
  }
  [[nodiscard]] std::vector<StoredResult> recent_results(
      const std::string& /*device_id*/, int /*joint_count*/,
      std::size_t /*max_cycles*/) const override {
    return {};
  }
  [[nodiscard]] std::vector<RebaselinePoint> rebaseline_marks(
      const std::string& /*device_id*/) const override {
    return {};
  }
  int rebaseline(const RebaselinePoint& /*mark*/) override {
    throw std::invalid_argument("no history");
  }

 private:
  std::vector<std::string>& stored_;
};

TEST(ServiceCycles, ACycleThatThrowsIsThatDevicesErrorAndTheOtherDeviceGoesOn) {
  constexpr int kDomain = 228;
  SignalFd signals;  // before any thread, as gravitasd does
  auto config = parse_config(
      "[daemon]\nrunner = \"synthetic\"\ncycles = 2\n[schedule]\ninterval = \"0\"\n"
      "[synthetic]\ncycle_time = \"20ms\"\n[dds]\ndomain = 228\n"
      "[[device]]\nid = \"good\"\nmodel = \"two-link\"\n"
      "[[device]]\nid = \"bad\"\nmodel = \"two-link\"\n",
      "test.toml");
  validate(config);
  dds::Participant participant(kDomain, dds::NetworkSettings{}, "test-service");
  dds::SampleReader<gravitas::msg::JointHealth> health(participant, dds::Channel::kHealth);

  std::vector<std::string> stored;
  ServiceHooks hooks;
  hooks.make_runner = [](const DaemonConfig& c,
                         const DeviceConfig& device) -> std::unique_ptr<CycleRunner> {
    if (device.id == "bad") return std::make_unique<ThrowingRunner>();
    return make_synthetic_runner(c, device);
  };
  hooks.joint_count = synthetic_joint_count;
  hooks.make_sink = [&](const DaemonConfig&) { return std::make_unique<CountingSink>(stored); };
  hooks.reload = [config] { return config; };
  Service service(config, hooks);
  int code = -1;
  EXPECT_NO_THROW(code = service.run(signals));
  EXPECT_EQ(code, 0);  // --cycles 2 done for both: the failed cycles count as the device's
  EXPECT_EQ(std::count(stored.begin(), stored.end(), "good"), 2);
  EXPECT_EQ(std::count(stored.begin(), stored.end(), "bad"), 0);

  // The writers live as long as the service: its last health is there for a late reader.
  std::vector<gravitas::msg::JointHealth> bad;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(10000);
  while (bad.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    for (auto& h : health.wait_and_take(milliseconds(50))) {
      if (h.device_id() == "bad" && h.cycle() == 2) bad.push_back(h);
    }
  }
  ASSERT_EQ(bad.size(), 2U);
  for (const auto& h : bad) {
    EXPECT_EQ(h.level(), 2) << h.message();
    EXPECT_EQ(h.message(), "cycle 2 failed: device 'two-link': gravity vector is not valid");
    EXPECT_EQ(h.model(), "two-link");
  }
}

}  // namespace
}  // namespace gravitas::daemon::service
