// How a quadmpc participant joins DDS: domain id and Fast DDS XML profile.
//
// Every program takes `--domain N` and `--profile NAME|FILE`; their defaults come from
// the environment (QUADMPC_DOMAIN, QUADMPC_PROFILE), then from the values below.
// Fault injection for tests: QUADMPC_DDS_DROP_PERCENT=P makes the participant send over a
// lossy UDP transport on 127.0.0.1 that drops P % of its DATA messages (Fast DDS's test
// transport), whatever the profile says; the tests use it to prove that a lost sample
// costs milliseconds, not a lock-step timeout.
// The `secure` profile (idl/dds/security.h) also needs the participant's role (which
// identity and grants it uses; each program sets its own, QUADMPC_ROLE overrides) and the
// directory `./quadmpc secure init` wrote (QUADMPC_SECURE_DIR).
// The `default` and `secure` profiles bind UDP to 127.0.0.1 only; QUADMPC_DDS_INTERFACES
// (or DdsOptions::interfaces) names the IPv4 addresses to bind instead ("any": every
// interface), for every UDPv4 transport a profile declares.
// A profile NAME is looked up as <dir>/<NAME>.xml in, in order: $QUADMPC_PROFILES_DIR,
// <executable dir>/../share/quadmpc/profiles, the source tree's deploy/profiles.
#pragma once

#include <string>
#include <string_view>

namespace quadmpc::dds {

/// Largest domain id whose RTPS ports stay below 65536 (7400 + 250·d + offsets).
inline constexpr int kMaxDomainId = 232;

struct DdsOptions {
  int domain = 0;                   ///< DDS domain id, 0..232. Env: QUADMPC_DOMAIN.
  std::string profile = "default";  ///< "default" (UDP on 127.0.0.1 + SHM), "loopback" (UDP
                                    ///< on 127.0.0.1 only), "secure" (loopback + DDS Security)
                                    ///< or a path to an XML file. Env: QUADMPC_PROFILE.
  std::string interfaces;           ///< Comma-separated IPv4 addresses UDP binds to instead of
                                    ///< the profile's; "any" = every interface; empty = the
                                    ///< profile's. Env: QUADMPC_DDS_INTERFACES.
  std::string role;                 ///< DDS Security role (sim, service, teleop, mission,
                                    ///< monitor); programs set theirs. Env: QUADMPC_ROLE.
  std::string secure_dir;           ///< Security material; empty = DefaultSecureDir()
                                    ///< (idl/dds/security.h). Env: QUADMPC_SECURE_DIR.
  int drop_data_percent = 0;        ///< Fault injection, 0..100 (see above); 0 = off.
                                    ///< Env: QUADMPC_DDS_DROP_PERCENT.

  /// Defaults overridden by QUADMPC_DOMAIN / QUADMPC_PROFILE / QUADMPC_DDS_DROP_PERCENT /
  /// QUADMPC_DDS_INTERFACES / QUADMPC_ROLE / QUADMPC_SECURE_DIR when set.
  /// `program_role` is the role when QUADMPC_ROLE is not set (each program passes its own).
  /// Throws std::invalid_argument naming the variable and its value when malformed.
  static DdsOptions FromEnvironment(const std::string& program_role = "");
};

/// Parses a domain id ("17"); throws std::invalid_argument naming `what` and the value
/// when it is not an integer in [0, kMaxDomainId].
int ParseDomainId(std::string_view text, std::string_view what);

/// Parses a percentage ("5"); throws std::invalid_argument naming `what` and the value
/// when it is not an integer in [0, 100].
int ParsePercent(std::string_view text, std::string_view what);

/// The options of a participant on a Unitree robot's own DDS network (rt/lowstate,
/// rt/lowcmd): those of `quadmpc_side` on `domain`, without DDS Security, which the
/// robot's firmware does not speak: the `secure` profile becomes `loopback` (the same
/// transport without the plugins), the role and secure directory are cleared; other
/// profiles and the interfaces are kept. Used by the bridge and by the sim playing a robot.
DdsOptions RobotNetworkOptions(const DdsOptions& quadmpc_side, int domain);

/// The XML file of a profile name or path; throws std::runtime_error listing the places
/// searched when it does not exist.
std::string ResolveProfileFile(const std::string& profile);

}  // namespace quadmpc::dds
