#include "clients/mission/mission_file.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace quadmpc::clients {
namespace {

/// The error message of parsing `text`, or "" when it parsed.
std::string ErrorOf(const std::string& text) {
  try {
    ParseMission(text, "m.yaml");
  } catch (const MissionError& e) { return e.what(); }
  return "";
}

TEST(MissionFile, ParsesTheIssueExampleAndCarriesFieldsOver) {
  const Mission m = ParseMission(R"(start_pose: lying
duration: 30.0
commands:
  - {t: 0.0, mode: stand}
  - {t: 3.0, mode: locomotion, gait: trot, height: 0.28, step_height: 0.08}
  - {t: 4.0, vx: 0.5}
  - {t: 9.0, vx: 0.3, vy: 0.1, yaw_rate: 0.8}
  - {t: 14.0, gait: bound}
  - {t: 26.0, mode: sit}
pushes:
  - {t: 12.0, fx: 0, fy: 50, fz: 0, duration: 0.1}
)",
                                 "dir/example.yaml");
  EXPECT_EQ(m.name, "example");
  EXPECT_EQ(m.start_pose, "lying");
  EXPECT_DOUBLE_EQ(m.duration, 30.0);
  ASSERT_EQ(m.commands.size(), 6u);
  EXPECT_EQ(m.commands[0].mode, msg::MODE_STAND);
  EXPECT_EQ(m.commands[0].gait, msg::GAIT_STAND);  // the first command's default
  EXPECT_EQ(m.commands[0].line, 4);
  // t 4.0 only sets vx: mode, gait and heights come from t 3.0.
  EXPECT_EQ(m.commands[2].mode, msg::MODE_LOCOMOTION);
  EXPECT_EQ(m.commands[2].gait, msg::GAIT_TROT);
  EXPECT_DOUBLE_EQ(m.commands[2].height, 0.28);
  EXPECT_DOUBLE_EQ(m.commands[2].step_height, 0.08);
  EXPECT_DOUBLE_EQ(m.commands[2].vx, 0.5);
  // t 14.0 changes the gait only; the velocities of t 9.0 stay.
  EXPECT_EQ(m.commands[4].gait, msg::GAIT_BOUND);
  EXPECT_DOUBLE_EQ(m.commands[4].vx, 0.3);
  EXPECT_DOUBLE_EQ(m.commands[4].vy, 0.1);
  EXPECT_DOUBLE_EQ(m.commands[4].yaw_rate, 0.8);
  EXPECT_EQ(m.commands[5].mode, msg::MODE_SIT);
  EXPECT_EQ(m.commands[5].gait, msg::GAIT_BOUND);
  ASSERT_EQ(m.pushes.size(), 1u);
  EXPECT_DOUBLE_EQ(m.pushes[0].fy, 50.0);
  EXPECT_DOUBLE_EQ(m.pushes[0].duration, 0.1);
  EXPECT_EQ(m.pushes[0].line, 11);
}

TEST(MissionFile, BlockStyleCommandsWork) {
  const Mission m = ParseMission(
      "duration: 5\ncommands:\n  - t: 0\n    mode: stand\n  - t: 2\n    mode: locomotion\n"
      "    gait: walk\n    vy: -0.2\n",
      "b.yaml");
  ASSERT_EQ(m.commands.size(), 2u);
  EXPECT_EQ(m.commands[1].gait, msg::GAIT_WALK);
  EXPECT_DOUBLE_EQ(m.commands[1].vy, -0.2);
  EXPECT_EQ(m.commands[1].line, 5);
  EXPECT_EQ(m.start_pose, "lying");
}

TEST(MissionFile, CommandAtFindsTheCommandInEffect) {
  const Mission m = ParseMission(
      "duration: 10\ncommands:\n  - {t: 1, mode: stand}\n  - {t: 4, mode: sit}\n", "c.yaml");
  EXPECT_EQ(m.CommandAt(0.5), nullptr);
  ASSERT_NE(m.CommandAt(1.0), nullptr);
  EXPECT_EQ(m.CommandAt(3.99)->mode, msg::MODE_STAND);
  EXPECT_EQ(m.CommandAt(4.0)->mode, msg::MODE_SIT);
}

TEST(MissionFile, UnknownCommandKeyNamesLineAndField) {
  const std::string e =
      ErrorOf("duration: 5\ncommands:\n  - {t: 0, mode: stand}\n  - {t: 1, vxx: 0.2}\n");
  EXPECT_NE(e.find("m.yaml:4: field 'vxx': unknown key"), std::string::npos) << e;
}

TEST(MissionFile, UnknownTopLevelKeyNamesLineAndField) {
  const std::string e = ErrorOf("duration: 5\nspeed: 3\ncommands:\n  - {t: 0, mode: stand}\n");
  EXPECT_NE(e.find("m.yaml:2: field 'speed': unknown key"), std::string::npos) << e;
}

TEST(MissionFile, UnknownPushKeyNamesLineAndField) {
  const std::string e = ErrorOf(
      "duration: 5\ncommands:\n  - {t: 0, mode: stand}\npushes:\n  - {t: 1, fy: 5, tau: 2}\n");
  EXPECT_NE(e.find("m.yaml:5: field 'tau': unknown key"), std::string::npos) << e;
}

TEST(MissionFile, BadValuesAreNamed) {
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, mode: run}\n")
                .find("m.yaml:3: field 'mode': 'run' is not one of passive|stand|locomotion"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, gait: hop}\n")
                .find("field 'gait': 'hop' is not one of stand|trot"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, vx: fast}\n")
                .find("m.yaml:3: field 'vx': expected a number, got 'fast'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, vx: .nan}\n").find("must be finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, height: -0.2}\n")
                .find("field 'height': must be >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\nstart_pose: sitting\ncommands:\n  - {t: 0}\n")
                .find("m.yaml:2: field 'start_pose': 'sitting' is not one of lying|standing"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: -1\ncommands:\n  - {t: 0}\n").find("field 'duration': must be > 0"),
            std::string::npos);
}

TEST(MissionFile, MissingPartsAreNamed) {
  EXPECT_NE(ErrorOf("commands:\n  - {t: 0}\n").find("field 'duration': missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 3\n").find("field 'commands': missing"), std::string::npos);
  EXPECT_NE(ErrorOf("duration: 3\ncommands:\n  - {mode: stand}\n")
                .find("m.yaml:3: field 't': every command needs a time"),
            std::string::npos);
  EXPECT_NE(ErrorOf("").find("a mission file is a map"), std::string::npos);
}

TEST(MissionFile, TimesMustIncreaseAndStayInsideTheMission) {
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 2}\n  - {t: 1}\n")
                .find("m.yaml:4: field 't': times must increase"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 2}\n  - {t: 2}\n").find("times must increase"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 6}\n").find("before the end of the mission"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: -1}\n").find("must be >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0}\npushes:\n  - {t: 1, duration: 0}\n")
                .find("m.yaml:5: field 'duration': must be > 0"),
            std::string::npos);
}

// Before: duplicate keys were accepted, the last one winning.
TEST(MissionFile, DuplicateKeysAreRefused) {
  EXPECT_NE(ErrorOf("duration: 5\ncommands:\n  - {t: 0, vx: 0.2, vx: 0.5}\n")
                .find("m.yaml:3: field 'vx': duplicate key in a command (first at line 3)"),
            std::string::npos)
      << ErrorOf("duration: 5\ncommands:\n  - {t: 0, vx: 0.2, vx: 0.5}\n");
  EXPECT_NE(ErrorOf("duration: 5\nduration: 20\ncommands:\n  - {t: 0}\n")
                .find("m.yaml:2: field 'duration': duplicate key in the mission (first at line 1)"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("duration: 5\ncommands:\n  - {t: 0}\npushes:\n  - t: 1\n    fy: 5\n    fy: 50\n")
          .find("m.yaml:7: field 'fy': duplicate key in a push (first at line 6)"),
      std::string::npos);
}

// Before: a 1e9 N push was passed on to the sim (--print-sim-args).
TEST(MissionFile, PushesAreBounded) {
  const std::string huge = "duration: 10\ncommands:\n  - {t: 0}\npushes:\n  - {t: 5, fy: 1.0e9}\n";
  EXPECT_NE(ErrorOf(huge).find("m.yaml:5: field 'fx, fy, fz': |force| = 1e+09 N must be <= 1000 N"),
            std::string::npos)
      << ErrorOf(huge);
  EXPECT_EQ(ErrorOf("duration: 10\ncommands:\n  - {t: 0}\npushes:\n  - {t: 5, fx: 600, fy: 800}\n"),
            "");
  EXPECT_NE(
      ErrorOf("duration: 10\ncommands:\n  - {t: 0}\npushes:\n  - {t: 5, fy: 5, duration: 60}\n")
          .find("m.yaml:5: field 'duration': must be <= 10 s, got 60"),
      std::string::npos);
}

// Before: a file without "commands" reported line 0.
TEST(MissionFile, EveryErrorHasALine) {
  EXPECT_EQ(ErrorOf("name: x\nduration: 3\n"),
            "m.yaml:1: field 'commands': missing: at least one command");
  EXPECT_EQ(ErrorOf("name: x\nduration: 3\ncommands:\n"),
            "m.yaml:3: field 'commands': missing: at least one command");
  EXPECT_EQ(ErrorOf("duration: 3\ncommands: 5\n"),
            "m.yaml:2: field 'commands': must be a list of {t: ..., ...} maps");
}

TEST(MissionFile, ADirectoryIsRefused) {
  try {
    LoadMission(QUADMPC_SOURCE_DIR "/missions");
    FAIL() << "a directory was accepted";
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find("missions: is a directory, not a mission file"),
              std::string::npos)
        << e.what();
  }
}

TEST(MissionFile, InvalidYamlNamesTheLine) {
  const std::string e = ErrorOf("duration: 5\ncommands:\n  - {t: 0, mode: stand\n");
  EXPECT_NE(e.find("m.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
}

TEST(MissionFile, EveryShippedMissionParses) {
  for (const char* name : {"demo", "test_stand_hold", "test_trot_in_place", "test_trot_forward",
                           "test_turn", "test_sidestep", "test_gait_sequence", "test_push"}) {
    const std::string path = std::string(QUADMPC_SOURCE_DIR) + "/missions/" + name + ".yaml";
    EXPECT_NO_THROW(LoadMission(path)) << path;
  }
  const Mission push = LoadMission(std::string(QUADMPC_SOURCE_DIR) + "/missions/test_push.yaml");
  ASSERT_EQ(push.pushes.size(), 1u);
  EXPECT_NEAR(push.pushes[0].fy * push.pushes[0].duration, 5.0, 1e-12);  // 5 N·s
}

TEST(MissionFile, UnreadableFileIsAnError) {
  EXPECT_THROW(LoadMission("/nonexistent/mission.yaml"), MissionError);
}

}  // namespace
}  // namespace quadmpc::clients
