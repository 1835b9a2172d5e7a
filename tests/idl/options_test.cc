// Domain and profile selection (idl/dds/options.h) and participant creation errors.
#include <cstdlib>

#include <gtest/gtest.h>

#include "idl/dds/options.h"
#include "idl/dds/participant.h"

namespace quadmpc::dds {
namespace {

TEST(DdsOptions, ParsesDomainIds) {
  EXPECT_EQ(ParseDomainId("0", "d"), 0);
  EXPECT_EQ(ParseDomainId("232", "d"), 232);
  for (const char* bad : {"", "-1", "233", "12x", "abc"}) {
    try {
      (void)ParseDomainId(bad, "--domain");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--domain must be an integer in [0, 232]"),
                std::string::npos) << e.what();
    }
  }
}

TEST(DdsOptions, EnvironmentOverridesDefaults) {
  setenv("QUADMPC_DOMAIN", "42", 1);
  setenv("QUADMPC_PROFILE", "loopback", 1);
  const DdsOptions options = DdsOptions::FromEnvironment();
  EXPECT_EQ(options.domain, 42);
  EXPECT_EQ(options.profile, "loopback");
  setenv("QUADMPC_DOMAIN", "999", 1);
  EXPECT_THROW((void)DdsOptions::FromEnvironment(), std::invalid_argument);
  unsetenv("QUADMPC_DOMAIN");
  unsetenv("QUADMPC_PROFILE");
  EXPECT_EQ(DdsOptions::FromEnvironment().domain, 0);
  EXPECT_EQ(DdsOptions::FromEnvironment().profile, "default");
}

TEST(DdsOptions, DropPercentageComesFromTheEnvironmentAndIsChecked) {
  unsetenv("QUADMPC_DDS_DROP_PERCENT");
  EXPECT_EQ(DdsOptions::FromEnvironment().drop_data_percent, 0) << "off by default";
  setenv("QUADMPC_DDS_DROP_PERCENT", "5", 1);
  EXPECT_EQ(DdsOptions::FromEnvironment().drop_data_percent, 5);
  for (const char* bad : {"101", "-1", "2.5", "x"}) {
    setenv("QUADMPC_DDS_DROP_PERCENT", bad, 1);
    try {
      (void)DdsOptions::FromEnvironment();
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("QUADMPC_DDS_DROP_PERCENT must be an integer percentage"),
                std::string::npos) << e.what();
    }
  }
  unsetenv("QUADMPC_DDS_DROP_PERCENT");
}

TEST(DdsOptions, ResolvesProfileNamesAndRejectsUnknown) {
  EXPECT_NE(ResolveProfileFile("loopback").find("loopback.xml"), std::string::npos);
  EXPECT_NE(ResolveProfileFile("default").find("default.xml"), std::string::npos);
  try {
    (void)ResolveProfileFile("no_such_profile");
    ADD_FAILURE() << "accepted an unknown profile";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_profile' not found; searched:"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ResolveProfileFile("/nonexistent/x.xml"), std::runtime_error);
}

TEST(Participant, CreatesWithLoopbackProfile) {
  DdsOptions options;
  options.domain = 231;
  options.profile = "loopback";
  Participant participant(options, "options_test");
  EXPECT_NE(participant.get(), nullptr);
  auto writer = participant.MakeWriter<msg::GaitCommand>();
  auto reader = participant.MakeReader<msg::GaitCommand>();
  EXPECT_TRUE(writer.WaitForMatch(std::chrono::seconds(5)));   // same participant matches
  EXPECT_EQ(reader.matched(), 1);
}

}  // namespace
}  // namespace quadmpc::dds
