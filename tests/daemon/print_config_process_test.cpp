// Process test of `gravitasd --print-config`: the merged configuration (file, then flags) as
// TOML that --config reads back to the same configuration.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/daemon/child_process.hpp"
#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

std::pair<int, std::string> print_config(std::vector<std::string> args) {
  args.insert(args.begin(), gravitasd_path());
  args.emplace_back("--print-config");
  return run_capture(args, milliseconds(20000));
}

TEST_F(GravitasdTest, PrintConfigPrintsTheMergedConfigurationWhichReadsBackTheSame) {
  const auto config = write_config(
      "merged.toml",
      "[daemon]\nrunner = \"synthetic\"\nworkers = 3\n"
      "[schedule]\ninterval = \"1h\"\ncheck_interval = \"5min\"\njitter = 0.25\n"
      "[[device]]\nid = \"left\"\nmodel = \"two-link\"\nseed = 7\nmethod = \"paper\"\n"
      "[[device]]\nid = \"right\"\nmodel = \"six-dof\"\n"
      "[thresholds]\noffset_ci95_halfwidth_warn_deg = 0.3\n"
      "[storage]\ntrace_max_age_days = 12.5\n"
      "[dds]\ndiscovery_servers = [\"127.0.0.1:11811\"]\nliveliness_lease = \"1500ms\"\n"
      "[commands]\ntoken = \"quote \\\" and back\\\\slash\"\n");
  const auto [code, merged] = print_config({"--config", config, "--interval", "2h", "--domain",
                                            "17", "--test-mode", "--db", path("flag.db")});
  ASSERT_EQ(code, 0) << merged;
  // The flags' values, not the file's; the file's values the flags leave alone.
  for (const std::string& line : std::vector<std::string>{
           "interval = \"2h\"", "check_interval = \"5m", "domain = 17", "test_mode = true",
           "path = \"" + path("flag.db") + "\"", "runner = \"synthetic\"", "workers = 3",
           "jitter = 0.25", "method = \"paper\"", "id = \"right\"", "trace_max_age_days = 12.5",
           "liveliness_lease = \"1s500ms\"", "offset_ci95_halfwidth_warn_deg = 0.3",
           "127.0.0.1:11811"}) {
    EXPECT_NE(merged.find(line), std::string::npos) << line << " in\n" << merged;
  }
  EXPECT_EQ(merged.find("\ninterval = \"1h\""), std::string::npos) << merged;

  const auto printed = write_config("printed.toml", merged);
  const auto [again_code, again] = print_config({"--config", printed});
  ASSERT_EQ(again_code, 0) << again;
  EXPECT_EQ(again, merged);

  // The embedded default too, and --print-default-config keeps its commented text.
  const auto [default_code, defaults] = print_config({});
  ASSERT_EQ(default_code, 0) << defaults;
  const auto [reread_code, reread] = print_config({"--config", write_config("d.toml", defaults)});
  ASSERT_EQ(reread_code, 0) << reread;
  EXPECT_EQ(reread, defaults);
  const auto [commented_code, commented] =
      run_capture({gravitasd_path(), "--print-default-config"}, milliseconds(20000));
  EXPECT_EQ(commented_code, 0);
  EXPECT_NE(commented.find("# gravitasd configuration. Every key is optional"), std::string::npos)
      << commented;

  // A configuration that does not validate is an error, not printed.
  const auto [bad_code, bad] =
      print_config({"--config", config, "--interval", "4min"});  // check_interval 5min >= 4min
  EXPECT_EQ(bad_code, 2) << bad;
  EXPECT_NE(bad.find("schedule.check_interval"), std::string::npos) << bad;
}

}  // namespace
}  // namespace gravitas::test
