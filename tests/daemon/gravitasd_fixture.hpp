#pragma once
// The fixture of the process tests that start the real gravitasd: a temporary directory per
// test, config files, the daemon as a child process, bounded sample collection.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "idl/gravitas.h"
#include "tests/daemon/child_process.hpp"

namespace gravitas::test {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
namespace gdds = gravitas::daemon::dds;

/// An executable or plugin of this build, or, when GRAVITAS_TEST_BUILD_DIR names another build
/// directory, that build's: CI's sanitizer steps run these tests, built once in release, against
/// their instrumented gravitasd, gravitas and simulator plugin (.ci/run).
inline std::string built(const char* this_build, const char* in_build_dir) {
  const char* dir = std::getenv("GRAVITAS_TEST_BUILD_DIR");
  return dir != nullptr && *dir != '\0' ? std::string(dir) + "/" + in_build_dir : this_build;
}
/// A wall-clock budget for a child of this build. Sanitizer children (GRAVITAS_TEST_BUILD_DIR set)
/// run 2-15x slower, ThreadSanitizer most of all, so a bound meant for the release daemon is
/// widened there instead of failing on instrumentation overhead.
inline milliseconds child_budget(milliseconds release_budget) {
  const char* dir = std::getenv("GRAVITAS_TEST_BUILD_DIR");
  return dir != nullptr && *dir != '\0' ? release_budget * 5 : release_budget;
}
inline std::string gravitasd_path() { return built(GRAVITASD_PATH, "bin/gravitasd"); }
inline std::string gravitas_cli_path() { return built(GRAVITAS_CLI_PATH, "bin/gravitas"); }
#ifdef SIMULATOR_DRIVER_PATH  // the executables that load the plugin define it
inline std::string simulator_driver_path() {
  return built(SIMULATOR_DRIVER_PATH, "lib/libgravitas-simulator.so");
}
#endif

class GravitasdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gravitasd-test-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// A config file of one synthetic two-link device `hand-1` that runs its first cycle at start
  /// and then only on command (interval 1h); `extra` is appended TOML.
  std::string one_synthetic_device(const std::string& name, const std::string& cycle_time,
                                   const std::string& extra = "") const {
    return write_config(name,
                        "[daemon]\nrunner = \"synthetic\"\n[schedule]\ninterval = \"1h\"\n"
                        "[[device]]\nid = \"hand-1\"\nmodel = \"two-link\"\n"
                        "[synthetic]\ncycle_time = \"" +
                            cycle_time + "\"\n" + extra);
  }

  std::string write_config(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }

  /// A daemon started again on the same database needs its own `log_name`.
  std::unique_ptr<ChildProcess> start(std::vector<std::string> args,
                                      std::map<std::string, std::string> env = {},
                                      const std::string& log_name = "gravitasd.log") {
    args.insert(args.begin(), gravitasd_path());
    args.push_back("--db");
    args.push_back(path("history.db"));
    return std::make_unique<ChildProcess>(args, env, path(log_name));
  }

  fs::path dir_;
};

/// A maintenance window (schedule.window) that opens two hours from now, local time, for an
/// hour: no scheduled full calibration runs while a test lasts.
inline std::string window_in_two_hours() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  const int opens = (local.tm_hour * 60 + local.tm_min + 120) % (24 * 60);
  const int closes = (opens + 60) % (24 * 60);
  char window[16];
  std::snprintf(window, sizeof window, "%02d:%02d-%02d:%02d", opens / 60, opens % 60, closes / 60,
                closes % 60);
  return window;
}

template <typename Sample, typename Done>
inline std::vector<Sample> collect(gdds::SampleReader<Sample>& reader, Done done,
                                   milliseconds timeout = milliseconds(10000)) {
  std::vector<Sample> all;
  const auto deadline = Clock::now() + timeout;
  while (!done(all) && Clock::now() < deadline) {
    for (auto& s : reader.wait_and_take(milliseconds(50))) {
      all.push_back(std::move(s));
    }
  }
  return all;
}

/// Polls the daemon's log (bounded) until `holds(log text)`; its last answer at the deadline.
template <typename Predicate>
inline bool poll_log(const ChildProcess& daemon, Predicate holds, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (holds(daemon.stderr_text())) {
      return true;
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  return holds(daemon.stderr_text());
}

/// Polls the daemon's log (bounded) until it contains `needle`.
inline bool wait_for_log(const ChildProcess& daemon, const std::string& needle,
                         milliseconds timeout = milliseconds(10000)) {
  return poll_log(
      daemon, [&](const std::string& text) { return text.find(needle) != std::string::npos; },
      timeout);
}

/// Polls the daemon's log (bounded) until calibration cycle `n` of `device` has ended: its
/// summary line ("<device> cycle <n>: <status>, worst joint ... cycles completed"), logged after
/// the level changes; the store sink's earlier "<device> cycle <n>: fault events ..." does not
/// count.
inline bool wait_for_cycle_end(const ChildProcess& daemon, const std::string& device, int n,
                               milliseconds timeout = milliseconds(10000)) {
  const std::string prefix = device + " cycle " + std::to_string(n) + ": ";
  const auto ended = [&](const std::string& text) {
    for (auto at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1)) {
      const auto end = text.find('\n', at);
      const std::string line = text.substr(at, end == std::string::npos ? end : end - at);
      if (line.find(" cycles completed") != std::string::npos) {
        return true;
      }
    }
    return false;
  };
  return poll_log(daemon, ended, timeout);
}

/// Sends `name` to `device` and expects a reply that accepts it (bounded by 5 s).
inline void expect_accepted(gdds::CommandClient& client, const std::string& name,
                            const std::map<std::string, std::string>& arguments = {},
                            const std::string& device = "hand-1") {
  const auto reply = client.call(name, device, arguments, "", milliseconds(5000));
  ASSERT_TRUE(reply) << name;
  EXPECT_TRUE(reply->accepted()) << reply->reason();
}

/// `gravitas faults --format json` on the test's database, parsed.
inline nlohmann::json cli_faults(const std::string& db, bool open_only) {
  std::vector<std::string> argv{gravitas_cli_path(), "faults", "--db", db, "--format", "json"};
  if (open_only) {
    argv.emplace_back("--open");
  }
  const auto [code, output] = run_capture(argv, milliseconds(20000));
  EXPECT_EQ(code, 0) << output;
  return nlohmann::json::parse(output.empty() ? "[]" : output);
}

inline std::set<std::pair<std::string, int>> keys_of(
    const std::vector<gravitas::msg::JointHealth>& all) {
  std::set<std::pair<std::string, int>> keys;
  for (const auto& h : all) {
    keys.insert({h.device_id(), h.joint()});
  }
  return keys;
}

}  // namespace gravitas::test
