#include "clients/teleop/teleop_keys.h"

#include <gtest/gtest.h>

#include "clients/common/msg_names.h"
#include "clients/teleop/status_view.h"

namespace quadmpc::clients {
namespace {

bool Contains(const std::vector<std::string>& messages, const std::string& part) {
  for (const auto& m : messages) {
    if (m.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(TeleopKeys, VelocityKeysStepAndClamp) {
  TeleopSettings s;
  s.vx_max = 0.25;
  TeleopCommand c;
  c.mode = msg::MODE_LOCOMOTION;
  EXPECT_EQ(ApplyKey('w', s, {}, &c), KeyEffect::kChanged);
  EXPECT_EQ(ApplyKey('w', s, {}, &c), KeyEffect::kChanged);
  EXPECT_DOUBLE_EQ(c.vx, 0.2);
  EXPECT_EQ(ApplyKey(kKeyUp, s, {}, &c), KeyEffect::kChanged);
  EXPECT_DOUBLE_EQ(c.vx, 0.25);                           // clamped to vx_max
  EXPECT_EQ(ApplyKey('w', s, {}, &c), KeyEffect::kNone);  // nothing changed: nothing to send
  ApplyKey('s', s, {}, &c);
  ApplyKey('s', s, {}, &c);
  ApplyKey('s', s, {}, &c);
  EXPECT_NEAR(c.vx, -0.05, 1e-12);
  ApplyKey('a', s, {}, &c);
  EXPECT_DOUBLE_EQ(c.vy, 0.1);  // a = left = +vy
  ApplyKey('d', s, {}, &c);
  ApplyKey('d', s, {}, &c);
  EXPECT_DOUBLE_EQ(c.vy, -0.1);
  ApplyKey('q', s, {}, &c);
  EXPECT_DOUBLE_EQ(c.yaw_rate, 0.2);  // q = turn left = +yaw
  ApplyKey(kKeyRight, s, {}, &c);
  ApplyKey('e', s, {}, &c);
  EXPECT_DOUBLE_EQ(c.yaw_rate, -0.2);
  EXPECT_EQ(ApplyKey(' ', s, {}, &c), KeyEffect::kChanged);
  EXPECT_EQ(c.vx, 0.0);
  EXPECT_EQ(c.vy, 0.0);
  EXPECT_EQ(c.yaw_rate, 0.0);
}

TEST(TeleopKeys, RepeatedStepsAreExact) {
  TeleopSettings s;
  TeleopCommand c;
  for (int i = 0; i < 3; ++i) ApplyKey('w', s, {}, &c);
  EXPECT_EQ(c.vx, 0.3);  // not 0.30000000000000004
}

TEST(TeleopKeys, ModesAndGaits) {
  TeleopSettings s;
  TeleopCommand c;
  ApplyKey('1', s, {}, &c);  // in passive a gait key only selects the gait
  EXPECT_EQ(c.mode, msg::MODE_PASSIVE);
  EXPECT_EQ(c.gait, msg::GAIT_TROT);
  ApplyKey('w', s, {}, &c);  // ... and so does a velocity key
  EXPECT_EQ(c.mode, msg::MODE_PASSIVE);
  ApplyKey('u', s, {}, &c);
  EXPECT_EQ(c.mode, msg::MODE_STAND);
  ApplyKey('4', s, {}, &c);  // standing: a gait key starts locomotion
  EXPECT_EQ(c.mode, msg::MODE_LOCOMOTION);
  EXPECT_EQ(c.gait, msg::GAIT_BOUND);
  ApplyKey('u', s, {}, &c);
  ApplyKey('q', s, {}, &c);  // standing: a velocity key starts locomotion
  EXPECT_EQ(c.mode, msg::MODE_LOCOMOTION);
  ApplyKey('0', s, {}, &c);
  EXPECT_EQ(c.gait, msg::GAIT_STAND);
  ApplyKey('6', s, {}, &c);
  EXPECT_EQ(c.gait, msg::GAIT_GALLOP);
  ApplyKey('j', s, {}, &c);
  EXPECT_EQ(c.mode, msg::MODE_SIT);
  ApplyKey('x', s, {}, &c);
  EXPECT_EQ(c.mode, msg::MODE_DAMP);
  ApplyKey('p', s, {}, &c);
  EXPECT_EQ(c.mode, msg::MODE_PASSIVE);
  EXPECT_EQ(ApplyKey('h', s, {}, &c), KeyEffect::kHelp);
  EXPECT_EQ(ApplyKey(kKeyEscape, s, {}, &c), KeyEffect::kQuit);
  EXPECT_EQ(ApplyKey(kKeyCtrlC, s, {}, &c), KeyEffect::kQuit);
  EXPECT_EQ(ApplyKey('z', s, {}, &c), KeyEffect::kNone);
}

TEST(TeleopKeys, HeightsStartFromTheReportedValueAndStayInRange) {
  TeleopSettings s;
  TeleopCommand c;
  ReportedHeights reported;
  reported.body_height = 0.27;
  ApplyKey('+', s, reported, &c);
  EXPECT_DOUBLE_EQ(c.body_height, 0.28);
  for (int i = 0; i < 10; ++i) ApplyKey('+', s, reported, &c);
  EXPECT_DOUBLE_EQ(c.body_height, s.height_max);
  TeleopCommand d;
  ApplyKey('-', s, {}, &d);  // nothing reported: from default_height
  EXPECT_DOUBLE_EQ(d.body_height, s.default_height - s.height_step);
  ApplyKey(']', s, {}, &d);
  EXPECT_DOUBLE_EQ(d.step_height, s.default_step_height + s.step_height_step);
  for (int i = 0; i < 30; ++i) ApplyKey('[', s, {}, &d);
  EXPECT_DOUBLE_EQ(d.step_height, s.step_height_min);
}

TEST(TeleopKeys, SettingsValidateOneMessagePerField) {
  TeleopSettings s;
  EXPECT_TRUE(s.Validate().empty());
  s.vx_step = -1;
  s.yaw_rate_max = 0;
  s.height_min = 0.4;
  const auto errors = s.Validate();
  EXPECT_TRUE(Contains(errors, "vx_step must be > 0"));
  EXPECT_TRUE(Contains(errors, "yaw_rate_max must be > 0"));
  EXPECT_TRUE(Contains(errors, "height_min must be <= height_max"));
  EXPECT_TRUE(Contains(errors, "default_height must be in [height_min, height_max]"));
}

TEST(TeleopSend, AssignmentsSetFieldsAndRejectBadWords) {
  TeleopCommand c;
  c.step_height = 0.07;
  EXPECT_TRUE(ApplyAssignments(
                  {"mode=locomotion", "gait=trot", "vx=0.4", "yaw_rate=-0.5", "height=0.27"}, &c)
                  .empty());
  EXPECT_EQ(c.mode, msg::MODE_LOCOMOTION);
  EXPECT_EQ(c.gait, msg::GAIT_TROT);
  EXPECT_DOUBLE_EQ(c.vx, 0.4);
  EXPECT_DOUBLE_EQ(c.yaw_rate, -0.5);
  EXPECT_DOUBLE_EQ(c.body_height, 0.27);
  EXPECT_DOUBLE_EQ(c.step_height, 0.07);  // left out: kept
  const auto errors = ApplyAssignments({"vx", "speed=2", "mode=fly", "vy=abc", "height=-1"}, &c);
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_TRUE(Contains(errors, "'vx' is not key=value"));
  EXPECT_TRUE(Contains(errors, "unknown key 'speed'"));
  EXPECT_TRUE(Contains(errors, "mode: 'fly' is not one of"));
  EXPECT_TRUE(Contains(errors, "vy: 'abc' is not a finite number"));
  EXPECT_TRUE(Contains(errors, "height must be >= 0"));
}

TEST(TeleopView, ShowsStatusAndStaleness) {
  StatusViewInput in;
  in.domain = 9;
  std::vector<std::string> lines = RenderStatus(in);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  EXPECT_NE(text.find("no ControllerStatus received yet"), std::string::npos);

  msg::ControllerStatus s;
  s.state(msg::STATE_LOCOMOTION);
  s.mpc_status(msg::MPC_SOLVED);
  s.mpc_solve_time(0.00123);
  s.measured_vx(0.37);
  s.fault(msg::FAULT_STALE_STATE);
  in.status = s;
  in.status_age_s = 2.5;
  text.clear();
  for (const auto& l : RenderStatus(in)) text += l + "\n";
  EXPECT_NE(text.find("state locomotion"), std::string::npos) << text;
  EXPECT_NE(text.find("solve 1.23 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("vx +0.37"), std::string::npos) << text;
  EXPECT_NE(text.find("stale_state"), std::string::npos) << text;
  EXPECT_NE(text.find("STALE"), std::string::npos) << text;
}

TEST(MsgNames, RoundTrip) {
  for (unsigned m = 0; m < 5; ++m) {
    EXPECT_EQ(ParseMode(ToString(static_cast<msg::Mode>(m))), static_cast<msg::Mode>(m));
  }
  for (unsigned g = 0; g < 7; ++g) {
    EXPECT_EQ(ParseGait(ToString(static_cast<msg::Gait>(g))), static_cast<msg::Gait>(g));
  }
  EXPECT_EQ(ParseGait("TROT"), msg::GAIT_TROT);
  EXPECT_FALSE(ParseMode("trot").has_value());
}

}  // namespace
}  // namespace quadmpc::clients
