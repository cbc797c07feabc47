// Daemon and DDS benchmarks, not run by ctest. Build with the release preset:
//   cmake --build --preset release --target dds_bench && build/release/bin/dds_bench
// - health publish-to-receive latency over UDP on 127.0.0.1 (median, p99), between two
//   participants with Fast DDS's intraprocess shortcut switched off, so the figure is loopback;
// - gravitasd's CPU share and RSS while idle between cycles, and while it calibrates the
//   simulated two-link back to back (estimator, storage, DDS).

#include <benchmark/benchmark.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "daemon/dds/daemon_publisher.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "tests/daemon/child_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace gdds = gravitas::daemon::dds;

gravitas::msg::JointHealth sample_health(int joint) {
  gravitas::msg::JointHealth h;
  h.device_id("bench");
  h.joint(static_cast<std::uint16_t>(joint));
  h.model("two-link");
  h.message("converged");
  h.calibration_status("converged");
  for (const char* name :
       {"gain_deg_per_v", "offset_deg", "gravity_moment_n_m", "inertia_kg_m2",
        "coulomb_friction_n_m", "viscous_friction_n_m_s_per_rad", "torque_residual_rms_n_m",
        "converged_after_s", "max_current_fraction"}) {
    gravitas::msg::Estimate e;
    e.name(name);
    e.value(1.0);
    e.ci95_low(0.9);
    e.ci95_high(1.1);
    h.estimates().push_back(e);
  }
  return h;
}

void BM_HealthPublishToReceiveLoopback(benchmark::State& state) {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

  constexpr int kDomain = 201;
  gdds::Participant writer_p(kDomain, gdds::NetworkSettings{}, "bench-writer");
  gdds::DaemonPublisher publisher(writer_p, gdds::TopicSettings{});
  gdds::Participant reader_p(kDomain, gdds::NetworkSettings{}, "bench-reader");
  gdds::SampleReader<gravitas::msg::JointHealth> reader(reader_p, gdds::Channel::kHealth);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (reader.events().matched_writers == 0 && Clock::now() < deadline) {
    reader.wait_and_take(milliseconds(50));
  }
  std::vector<double> latencies_us;
  std::uint64_t cycle = 0;
  for (auto _ : state) {
    auto h = sample_health(1);
    h.cycle(++cycle);
    const auto t0 = Clock::now();
    if (const auto error = publisher.publish_health({h}); !error.empty()) {
      throw std::runtime_error(error);
    }
    bool got = false;
    while (!got && Clock::now() - t0 < std::chrono::seconds(2)) {
      for (const auto& s : reader.wait_and_take(milliseconds(100))) {
        got = got || s.cycle() == cycle;
      }
    }
    if (!got) {
      state.SkipWithError("a health sample was not received within 2 s");
      break;
    }
    latencies_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  if (latencies_us.empty()) {
    return;
  }
  std::sort(latencies_us.begin(), latencies_us.end());
  const auto at = [&](double q) {
    return latencies_us[static_cast<std::size_t>(q * static_cast<double>(latencies_us.size() - 1))];
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = latencies_us.back();
}
// Each iteration publishes the health of a joint and the ROS twin, and waits for the sample.
BENCHMARK(BM_HealthPublishToReceiveLoopback)->Iterations(2000)->Unit(benchmark::kMicrosecond);

struct ProcessUsage {
  double cpu_s = 0.0;
  double rss_mb = 0.0;
};

ProcessUsage usage_of(pid_t pid) {
  ProcessUsage usage;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::vector<std::string> f;
  for (std::string field; fields >> field;) {
    f.push_back(field);
  }
  // After the command: field 14 (utime) and 15 (stime) are at 11 and 12 here.
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  usage.cpu_s = (std::stod(f.at(11)) + std::stod(f.at(12))) / ticks;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) {
      usage.rss_mb = std::stod(line.substr(6)) / 1024.0;
    }
  }
  return usage;
}

void measure_daemon(benchmark::State& state, const std::string& config_text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("gravitas-dds-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream((dir / "bench.toml").string()) << config_text;
  for (auto _ : state) {
    gravitas::test::ChildProcess daemon({GRAVITASD_PATH, "--config", (dir / "bench.toml").string(),
                                         "--db", (dir / "history.db").string(), "--domain", "202"},
                                        {}, (dir / "gravitasd.log").string());
    std::this_thread::sleep_for(std::chrono::seconds(3));  // start-up and first cycle done
    const auto before = usage_of(daemon.pid());
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::seconds(10));
    const auto after = usage_of(daemon.pid());
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.counters["cpu_percent_of_a_core"] = 100.0 * (after.cpu_s - before.cpu_s) / wall_s;
    state.counters["rss_mb"] = after.rss_mb;
    daemon.signal(SIGTERM);
    daemon.wait(milliseconds(3000));
  }
  std::filesystem::remove_all(dir);
}

void BM_GravitasdIdleBetweenCycles(benchmark::State& state) {
  measure_daemon(state, R"(
[daemon]
runner = "estimator"
[schedule]
interval = "1h"
[[device]]
id = "hand-1"
model = "two-link"
)");
}
BENCHMARK(BM_GravitasdIdleBetweenCycles)->Iterations(1)->Unit(benchmark::kSecond);

void BM_GravitasdDuringBackToBackCalibrations(benchmark::State& state) {
  measure_daemon(state, R"(
[daemon]
runner = "estimator"
[schedule]
interval = "0"
[[device]]
id = "hand-1"
model = "two-link"
)");
}
BENCHMARK(BM_GravitasdDuringBackToBackCalibrations)->Iterations(1)->Unit(benchmark::kSecond);

// The daemon's own health publications while its pool calibrates a fleet back to back: latency
// from the write (the sample's source timestamp) to the reception by a reader in this process
// (Fast DDS's reception timestamp). Argument: daemon.workers (the machine's cores, or one less).
void BM_DaemonHealthLatencyWhilePoolCalibrates(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gravitas-dds-bench-pool-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string config = "[daemon]\nworkers = " + std::to_string(state.range(0)) +
                       "\n[schedule]\ninterval = \"0\"\n[storage]\nretention_interval = \"0\"\n";
  for (int d = 1; d <= 40; ++d) {
    config += "[[device]]\nid = \"hand-" + std::to_string(d) +
              "\"\nmodel = \"two-link\"\nseed = " + std::to_string(d) + "\n";
  }
  std::ofstream((dir / "pool.toml").string()) << config;
  constexpr int kDomain = 203;
  for (auto _ : state) {
    gdds::Participant reader_p(kDomain, gdds::NetworkSettings{}, "bench-reader");
    auto& reader = reader_p.create_reader(gdds::Channel::kHealth);
    gravitas::test::ChildProcess daemon(
        {GRAVITASD_PATH, "--config", (dir / "pool.toml").string(), "--db",
         (dir / "history.db").string(), "--domain", std::to_string(kDomain)},
        {}, (dir / "gravitasd.log").string());
    std::vector<double> latencies_us;
    const auto end = Clock::now() + std::chrono::seconds(25);
    const auto measure_from = Clock::now() + std::chrono::seconds(5);  // after start-up
    gravitas::msg::JointHealth sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (Clock::now() < end) {
      while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && Clock::now() >= measure_from) {
          latencies_us.push_back(static_cast<double>(info.reception_timestamp.to_ns() -
                                                     info.source_timestamp.to_ns()) /
                                 1000.0);
        }
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    daemon.signal(SIGTERM);
    daemon.wait(milliseconds(3000));
    std::sort(latencies_us.begin(), latencies_us.end());
    const auto at = [&](double q) {
      return latencies_us.empty() ? 0.0
                                  : latencies_us[static_cast<std::size_t>(
                                        q * static_cast<double>(latencies_us.size() - 1))];
    };
    state.counters["samples"] = static_cast<double>(latencies_us.size());
    state.counters["median_us"] = at(0.5);
    state.counters["p99_us"] = at(0.99);
    state.counters["max_us"] = latencies_us.empty() ? 0.0 : latencies_us.back();
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_DaemonHealthLatencyWhilePoolCalibrates)
    ->Arg(2)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
