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

// `secure`: DDS security authorises state-changing commands (an operator's daemon); without it
// and without a token only get_state is accepted outside test mode.
CommandPolicy policy(bool test_mode, const std::string& token = "", bool secure = true) {
  CommandPolicy p;
  p.test_mode = test_mode;
  p.token = token;
  p.secure = secure;
  p.device_ids = {"hand-1", "hand-2"};
  p.joint_counts = {2, 6};
  return p;
}

TEST(Command, AcceptsTheWellFormedOnes) {
  for (const char* name : {"calibrate", "self_test", "check", "get_state"}) {
    const auto check = check_command(request(name), policy(false));
    ASSERT_TRUE(check.command) << name << ": " << check.reason;
    EXPECT_TRUE(check.command->device_id.empty());
    EXPECT_EQ(command_name(check.command->kind), std::string(name));
  }
  const auto check =
      check_command(request("inject_fault", "hand-2",
                            {{"kind", "sensor_gain"}, {"joint", "6"}, {"magnitude", "0.01"}}),
                    policy(true));
  ASSERT_TRUE(check.command) << check.reason;
  EXPECT_EQ(check.command->kind, CommandKind::kInjectFault);
  EXPECT_EQ(check.command->fault->joint, 5);  // 0-based, as the plant takes it
  EXPECT_DOUBLE_EQ(check.command->fault->magnitude, 0.01);
  EXPECT_EQ(check.command->fault->kind, plant::FaultKind::kSensorGain);
  EXPECT_EQ(check.command->fault->profile, plant::FaultProfile::kStep);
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
      args["magnitude"] = kind == "sensor_noise" ? "2" : "0.1";  // noise: a multiple, >= 1
    }
    const auto check = check_command(request("inject_fault", "hand-1", args), policy(true));
    EXPECT_TRUE(check.command) << kind << ": " << check.reason;
  }
}

// Each magnitude the plant refuses (plant::SimulatedHand::inject) ended the daemon at its next
// cycle when the command accepted it; the command refuses it now, naming the range.
TEST(Command, FaultMagnitudesOutsideThePlantsRangeAreRefused) {
  struct Case {
    const char* kind;
    const char* magnitude;
    const char* range;
  };
  const std::vector<Case> refused{
      {"sensor_gain", "-1", "> -1"},       {"sensor_gain", "-2.5", "> -1"},
      {"motor_torque", "1", "[0, 1)"},     {"motor_torque", "-0.1", "[0, 1)"},
      {"tendon_stiffness", "1", "[0, 1)"}, {"tendon_stiffness", "7", "[0, 1)"},
      {"sensor_noise", "0.5", ">= 1"},     {"tendon_slack", "-0.1", ">= 0"},
      {"tendon_friction", "-1", ">= 0"},
  };
  for (const auto& c : refused) {
    const auto check =
        check_command(request("inject_fault", "hand-1",
                              {{"kind", c.kind}, {"joint", "1"}, {"magnitude", c.magnitude}}),
                      policy(true));
    EXPECT_FALSE(check.command) << c.kind << " " << c.magnitude;
    EXPECT_NE(
        check.reason.find(std::string(c.kind) + " magnitude " + c.magnitude + " is out of range"),
        std::string::npos)
        << check.reason;
    EXPECT_NE(check.reason.find(c.range), std::string::npos) << check.reason;
  }
  const std::vector<std::pair<const char*, const char*>> accepted{
      {"sensor_gain", "-0.99"}, {"motor_torque", "0.99"}, {"tendon_stiffness", "0"},
      {"sensor_noise", "1"},    {"tendon_slack", "0"},    {"sensor_offset", "-30"}};
  for (const auto& [kind, magnitude] : accepted) {
    const auto check =
        check_command(request("inject_fault", "hand-1",
                              {{"kind", kind}, {"joint", "1"}, {"magnitude", magnitude}}),
                      policy(true));
    EXPECT_TRUE(check.command) << kind << " " << magnitude << ": " << check.reason;
  }
}

TEST(Command, TokensAreComparedWholly) {
  EXPECT_TRUE(token_matches("s3cret", "s3cret"));
  EXPECT_TRUE(token_matches("", ""));
  EXPECT_FALSE(token_matches("s3cre", "s3cret"));
  EXPECT_FALSE(token_matches("s3cret!", "s3cret"));
  EXPECT_FALSE(token_matches("", "s3cret"));
  EXPECT_FALSE(token_matches("S3cret", "s3cret"));
  EXPECT_FALSE(token_matches("s3crex", "s3cret"));
  // A NUL inside is part of the token, not its end.
  EXPECT_FALSE(token_matches(std::string_view("s3cret\0x", 8), "s3cret"));
  EXPECT_TRUE(token_matches(std::string_view("a\0b", 3), std::string_view("a\0b", 3)));
}

TEST(Command, StateChangingCommandsNeedAnAuthority) {
  // No token, no DDS security, no test mode: anyone on the machine could calibrate.
  const auto open = policy(false, "", false);
  for (const char* name : {"calibrate", "self_test"}) {
    const auto refused = check_command(request(name), open);
    EXPECT_FALSE(refused.command) << name;
    EXPECT_NE(refused.reason.find("unauthorised: " + std::string(name) + " changes state"),
              std::string::npos)
        << refused.reason;
    EXPECT_NE(refused.reason.find("[commands] token or [dds.security]"), std::string::npos);
  }
  EXPECT_FALSE(check_command(request("rebaseline", "hand-1"), open).command);
  EXPECT_TRUE(check_command(request("get_state"), open).command);
  // Each authority on its own is enough.
  auto with_token = request("calibrate");
  with_token.token("t");
  EXPECT_TRUE(check_command(with_token, policy(false, "t", false)).command);
  EXPECT_TRUE(check_command(request("calibrate"), policy(false, "", true)).command);
  EXPECT_TRUE(check_command(request("calibrate"), policy(true, "", false)).command);
  EXPECT_TRUE(changes_state(CommandKind::kRebaseline));
  EXPECT_FALSE(changes_state(CommandKind::kGetState));
}

TEST(Command, SenderTextInReasonsIsBoundedAndEscaped) {
  const std::string hostile = "\x1b[2J\r" + std::string(1 << 20, 'A') + "\\";
  for (const auto& r :
       {request(hostile), request("calibrate", hostile),
        request("inject_fault", "hand-1", {{"kind", hostile}, {"joint", "1"}}),
        request("inject_fault", "hand-1", {{"kind", "sensor_gain"}, {"joint", hostile}}),
        request("get_state", "", {{hostile, "1"}})}) {
    const auto check = check_command(r, policy(true));
    ASSERT_FALSE(check.command);
    EXPECT_LT(check.reason.size(), 400U) << check.reason.substr(0, 400);
    EXPECT_EQ(check.reason.find('\x1b'), std::string::npos) << check.reason;
    EXPECT_EQ(check.reason.find('\r'), std::string::npos) << check.reason;
    EXPECT_NE(check.reason.find("\\x1b[2J\\x0dAAA"), std::string::npos) << check.reason;
    EXPECT_NE(check.reason.find("...(" + std::to_string(hostile.size()) + " bytes)"),
              std::string::npos)
        << check.reason;
  }
  EXPECT_EQ(excerpt("a\\b\x7f\xc3\xa9", 64), "a\\x5cb\\x7f\\xc3\\xa9");
  EXPECT_EQ(excerpt("abcdef", 3), "abc...(6 bytes)");
  EXPECT_EQ(excerpt("abc", 3), "abc");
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

TEST(Command, RollbackTakesAnOptionalVersionAndReason) {
  const auto before = check_command(request("rollback", "hand-1"), policy(false));
  ASSERT_TRUE(before.command) << before.reason;
  EXPECT_EQ(before.command->kind, CommandKind::kRollback);
  ASSERT_TRUE(before.command->rollback);
  EXPECT_EQ(before.command->rollback->version, 0U) << "the one before the active one";
  const auto chosen = check_command(
      request("rollback", "hand-2", {{"version", "18446744073709551615"}, {"reason", "bad gain"}}),
      policy(false));
  ASSERT_TRUE(chosen.command) << chosen.reason;
  EXPECT_EQ(chosen.command->rollback->version, 18446744073709551615ULL);
  EXPECT_EQ(chosen.command->rollback->reason, "bad gain");
  EXPECT_STREQ(command_name(CommandKind::kRollback), "rollback");
  EXPECT_TRUE(changes_state(CommandKind::kRollback));

  const auto refused = [](const gravitas::msg::CommandRequest& r) {
    const auto check = check_command(r, policy(false));
    EXPECT_FALSE(check.command) << "accepted: " << r.command() << " " << r.device_id();
    return check.reason;
  };
  EXPECT_NE(refused(request("rollback")).find("rollback needs a device_id"), std::string::npos);
  for (const char* version : {"0", "-1", "1.5", "", "two", "18446744073709551616", " 3"}) {
    const auto why = refused(request("rollback", "hand-1", {{"version", version}}));
    EXPECT_NE(why.find("version '" + std::string(version) + "' is not a calibration version"),
              std::string::npos)
        << why;
  }
  EXPECT_NE(refused(request("rollback", "hand-1", {{"reason", "two\nlines"}})).find("printable"),
            std::string::npos);
  EXPECT_NE(refused(request("rollback", "hand-1", {{"joint", "1"}}))
                .find("rollback has no argument 'joint' (allowed: version, reason)"),
            std::string::npos);
  const auto open = check_command(request("rollback", "hand-1"), policy(false, "", false));
  EXPECT_FALSE(open.command) << "a rollback needs an authority";
}

}  // namespace
}  // namespace gravitas::daemon::dds
