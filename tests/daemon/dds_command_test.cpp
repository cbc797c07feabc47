// Validation of DDS commands: malformed and unauthorised requests are refused with a reason.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "daemon/dds/command.hpp"

namespace gravitas::daemon::dds {
namespace {

gravitas::msg::CommandRequest request(const std::string& command, const std::string& device = "",
                                      const std::map<std::string, std::string>& args = {}) {
  gravitas::msg::CommandRequest r;
  r.client_id("test");
  r.request_id(1);
  r.command(command);
  r.device_id(device);
  for (const auto& [k, v] : args) {
    gravitas::msg::Argument a;
    a.key(k);
    a.value(v);
    r.arguments().push_back(a);
  }
  return r;
}

CommandPolicy policy(bool test_mode, const std::string& token = "") {
  CommandPolicy p;
  p.test_mode = test_mode;
  p.token = token;
  p.device_ids = {"hand-1", "hand-2"};
  p.joint_counts = {2, 6};
  return p;
}

TEST(Command, AcceptsTheWellFormedOnes) {
  for (const char* name : {"calibrate", "self_test", "get_state"}) {
    const auto check = check_command(request(name), policy(false));
    ASSERT_TRUE(check.command) << name << ": " << check.reason;
    EXPECT_TRUE(check.command->device_id.empty());
  }
  const auto check =
      check_command(request("inject_fault", "hand-2",
                            {{"kind", "sensor_gain"}, {"joint", "6"}, {"magnitude", "0.01"}}),
                    policy(true));
  ASSERT_TRUE(check.command) << check.reason;
  EXPECT_EQ(check.command->kind, CommandKind::kInjectFault);
  EXPECT_EQ(check.command->fault->joint, 6);
  EXPECT_DOUBLE_EQ(check.command->fault->magnitude, 0.01);
  EXPECT_EQ(check.command->fault->profile, "step");
}

TEST(Command, FaultInjectionOnlyInTestMode) {
  const auto inject = request("inject_fault", "hand-1",
                              {{"kind", "sensor_offset"}, {"joint", "1"}, {"magnitude", "0.5"}});
  const auto refused = check_command(inject, policy(false));
  EXPECT_FALSE(refused.command);
  EXPECT_NE(refused.reason.find("unauthorised"), std::string::npos) << refused.reason;
  EXPECT_NE(refused.reason.find("--test-mode"), std::string::npos) << refused.reason;
  EXPECT_FALSE(check_command(request("clear_faults", "hand-1"), policy(false)).command);
  EXPECT_TRUE(check_command(inject, policy(true)).command);
}

TEST(Command, TokenIsRequiredWhenConfigured) {
  auto r = request("calibrate");
  const auto refused = check_command(r, policy(false, "s3cret"));
  EXPECT_FALSE(refused.command);
  EXPECT_NE(refused.reason.find("token"), std::string::npos);
  r.token("s3cret");
  EXPECT_TRUE(check_command(r, policy(false, "s3cret")).command);
}

TEST(Command, MalformedRequestsSayWhatIsWrong) {
  struct Case {
    gravitas::msg::CommandRequest request;
    const char* needle;
  };
  auto no_client = request("calibrate");
  no_client.client_id("");
  const std::vector<Case> cases{
      {no_client, "client_id"},
      {request("reboot"), "unknown command 'reboot'"},
      {request("calibrate", "hand-9"), "unknown device 'hand-9'"},
      {request("calibrate", "", {{"x", "1"}}), "takes no arguments"},
      {request("inject_fault", "", {{"kind", "sensor_gain"}}), "needs a device_id"},
      {request("inject_fault", "hand-1", {{"joint", "1"}, {"magnitude", "1"}}), "'kind'"},
      {request("inject_fault", "hand-1", {{"kind", "gremlins"}, {"joint", "1"}}),
       "unknown fault kind"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_gain"}, {"joint", "3"}, {"magnitude", "1"}}),
       "1..2"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_gain"}, {"joint", "x"}, {"magnitude", "1"}}),
       "joint 'x'"},
      {request("inject_fault", "hand-1", {{"kind", "sensor_gain"}, {"joint", "1"}}),
       "needs a 'magnitude'"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_gain"}, {"joint", "1"}, {"magnitude", "nan"}}),
       "finite"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_stuck"}, {"joint", "1"}, {"magnitude", "1"}}),
       "takes no magnitude"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_gain"}, {"joint", "1"}, {"magnitude", "1"}, {"profile", "ramp"}}),
       "ramp_s > 0"},
      {request("inject_fault", "hand-1",
               {{"kind", "sensor_gain"}, {"joint", "1"}, {"magnitude", "1"}, {"colour", "red"}}),
       "no argument 'colour'"},
  };
  for (const auto& c : cases) {
    const auto check = check_command(c.request, policy(true));
    EXPECT_FALSE(check.command) << c.needle;
    EXPECT_NE(check.reason.find(c.needle), std::string::npos)
        << "expected '" << c.needle << "' in: " << check.reason;
  }
}

TEST(Command, EveryFaultKindNameIsAccepted) {
  for (const auto& kind : fault_kind_names()) {
    std::map<std::string, std::string> args{{"kind", kind}, {"joint", "2"}};
    if (kind != "sensor_stuck" && kind != "tendon_break") {
      args["magnitude"] = "0.1";
    }
    const auto check = check_command(request("inject_fault", "hand-1", args), policy(true));
    EXPECT_TRUE(check.command) << kind << ": " << check.reason;
  }
}

TEST(Command, RebaselineIsAnOperatorsCommandWithOptionalJointAndReason) {
  // Outside test mode: a repair is not a test.
  const auto all = check_command(request("rebaseline", "hand-2"), policy(false));
  ASSERT_TRUE(all.command) << all.reason;
  EXPECT_EQ(all.command->kind, CommandKind::kRebaseline);
  EXPECT_EQ(all.command->device_id, "hand-2");
  ASSERT_TRUE(all.command->rebaseline);
  EXPECT_EQ(all.command->rebaseline->joint, 0);
  EXPECT_EQ(all.command->rebaseline->reason, "");

  const auto one = check_command(
      request("rebaseline", "hand-2", {{"joint", "6"}, {"reason", "sensor replaced"}}),
      policy(false));
  ASSERT_TRUE(one.command) << one.reason;
  EXPECT_EQ(one.command->rebaseline->joint, 6);
  EXPECT_EQ(one.command->rebaseline->reason, "sensor replaced");
  EXPECT_STREQ(command_name(CommandKind::kRebaseline), "rebaseline");

  const std::string longest(kMaxRebaselineReason, 'x');
  EXPECT_TRUE(
      check_command(request("rebaseline", "hand-1", {{"reason", longest}}), policy(false)).command);
}

TEST(Command, RebaselineRefusalsSayWhatIsWrong) {
  const auto refused = [](const gravitas::msg::CommandRequest& r, const std::string& token = "") {
    const auto check = check_command(r, policy(false, token));
    EXPECT_FALSE(check.command) << "accepted: " << r.command() << " " << r.device_id();
    return check.reason;
  };
  EXPECT_NE(refused(request("rebaseline")).find("needs a device_id"), std::string::npos);
  EXPECT_NE(refused(request("rebaseline", "hand-9")).find("unknown device 'hand-9'"),
            std::string::npos);
  for (const char* joint : {"0", "3", "-1", "one", "1.5", ""}) {
    const auto why = refused(request("rebaseline", "hand-1", {{"joint", joint}}));
    EXPECT_NE(why.find("joint '" + std::string(joint) + "' is not a joint of hand-1 (1..2"),
              std::string::npos)
        << why;
  }
  const auto too_long = refused(
      request("rebaseline", "hand-1", {{"reason", std::string(kMaxRebaselineReason + 1, 'x')}}));
  EXPECT_NE(too_long.find("201 bytes long (at most 200)"), std::string::npos) << too_long;
  for (const char* text : {"line\nbreak", "tab\there", "bell\a", "esc\x1b[31m", "del\x7f"}) {
    const auto why = refused(request("rebaseline", "hand-1", {{"reason", text}}));
    EXPECT_NE(why.find("control character"), std::string::npos) << why;
  }
  EXPECT_NE(refused(request("rebaseline", "hand-1", {{"magnitude", "1"}}))
                .find("rebaseline has no argument 'magnitude' (allowed: joint, reason)"),
            std::string::npos);
  EXPECT_NE(refused(request("rebaseline", "hand-1"), "secret").find("unauthorised"),
            std::string::npos);
  auto with_token = request("rebaseline", "hand-1");
  with_token.token("secret");
  EXPECT_TRUE(check_command(with_token, policy(false, "secret")).command);
}

}  // namespace
}  // namespace gravitas::daemon::dds
