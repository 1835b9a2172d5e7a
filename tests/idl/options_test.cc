// Domain and profile selection (idl/dds/options.h) and participant creation errors.
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "idl/dds/options.h"
#include "idl/dds/participant.h"
#include "tests/support/test_domain.h"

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
                std::string::npos)
          << e.what();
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

TEST(DdsOptions, RoleInterfacesAndSecureDirComeFromTheEnvironment) {
  EXPECT_EQ(DdsOptions::FromEnvironment("sim").role, "sim") << "the program's role";
  setenv("QUADMPC_ROLE", "monitor", 1);
  setenv("QUADMPC_DDS_INTERFACES", "any", 1);
  setenv("QUADMPC_SECURE_DIR", "/x/secure", 1);
  const DdsOptions options = DdsOptions::FromEnvironment("sim");
  EXPECT_EQ(options.role, "monitor");
  EXPECT_EQ(options.interfaces, "any");
  EXPECT_EQ(options.secure_dir, "/x/secure");
  unsetenv("QUADMPC_ROLE");
  unsetenv("QUADMPC_DDS_INTERFACES");
  unsetenv("QUADMPC_SECURE_DIR");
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
      EXPECT_NE(
          std::string(e.what()).find("QUADMPC_DDS_DROP_PERCENT must be an integer percentage"),
          std::string::npos)
          << e.what();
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
              std::string::npos)
        << e.what();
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
  EXPECT_TRUE(writer.WaitForMatch(std::chrono::seconds(5)));  // same participant matches
  EXPECT_EQ(reader.matched(), 1);
}

// The local IPv4 addresses (hex, as /proc/net/udp prints them) of UDP sockets on the
// unicast ports of `domain` (7410 + 250·d and up; the multicast ports 7400/7401 + 250·d
// bind every interface to receive multicast, whatever the whitelist).
std::set<std::string> UnicastBindAddresses(int domain) {
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  std::set<std::string> addresses;
  while (std::getline(udp, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;  // "0100007F:1CF2"
    const int port = std::stoi(local.substr(local.find(':') + 1), nullptr, 16);
    if (port >= 7410 + 250 * domain && port < 7400 + 250 * (domain + 1)) {
      addresses.insert(local.substr(0, local.find(':')));
    }
  }
  return addresses;
}

TEST(Participant, DefaultProfileBindsLoopbackUnlessInterfacesAreNamed) {
  DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "default";
  {
    Participant participant(options, "options_test_default");
    EXPECT_EQ(UnicastBindAddresses(options.domain), std::set<std::string>{"0100007F"})
        << "127.0.0.1 only";
  }
  options.interfaces = "any";
  {
    Participant participant(options, "options_test_any");
    EXPECT_EQ(UnicastBindAddresses(options.domain), std::set<std::string>{"00000000"})
        << "every interface";
  }
  options.interfaces = "127.0.0.1,eth0";
  try {
    Participant participant(options, "options_test_bad_interface");
    ADD_FAILURE() << "accepted an interface name";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("comma-separated IPv4 addresses, got '127.0.0.1,eth0'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace quadmpc::dds
