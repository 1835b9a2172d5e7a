#include "idl/dds/options.h"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

namespace quadmpc::dds {
namespace fs = std::filesystem;

namespace {
// A decimal integer in [lo, hi]; otherwise std::invalid_argument
// "<what> must be <kind> in [lo, hi], got '<text>'".
int ParseIntInRange(std::string_view text, std::string_view what, long lo, long hi,
                    const char* kind) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end == nullptr || *end != '\0' || errno != 0 || value < lo || value > hi) {
    throw std::invalid_argument(std::string(what) + " must be " + kind + " in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + s +
                                "'");
  }
  return static_cast<int>(value);
}
}  // namespace

int ParseDomainId(std::string_view text, std::string_view what) {
  return ParseIntInRange(text, what, 0, kMaxDomainId, "an integer");
}

int ParsePercent(std::string_view text, std::string_view what) {
  return ParseIntInRange(text, what, 0, 100, "an integer percentage");
}

DdsOptions DdsOptions::FromEnvironment(const std::string& program_role) {
  DdsOptions options;
  options.role = program_role;
  if (const char* domain = std::getenv("QUADMPC_DOMAIN"); domain != nullptr && *domain) {
    options.domain = ParseDomainId(domain, "QUADMPC_DOMAIN");
  }
  if (const char* profile = std::getenv("QUADMPC_PROFILE"); profile != nullptr && *profile) {
    options.profile = profile;
  }
  for (const auto& [name, field] : {std::pair{"QUADMPC_DDS_INTERFACES", &options.interfaces},
                                    std::pair{"QUADMPC_ROLE", &options.role},
                                    std::pair{"QUADMPC_SECURE_DIR", &options.secure_dir}}) {
    if (const char* value = std::getenv(name); value != nullptr && *value) *field = value;
  }
  if (const char* drop = std::getenv("QUADMPC_DDS_DROP_PERCENT"); drop != nullptr && *drop) {
    options.drop_data_percent = ParsePercent(drop, "QUADMPC_DDS_DROP_PERCENT");
  }
  return options;
}

DdsOptions RobotNetworkOptions(const DdsOptions& quadmpc_side, int domain) {
  DdsOptions robot = quadmpc_side;
  robot.domain = domain;
  if (robot.profile == "secure") robot.profile = "loopback";
  robot.role.clear();
  robot.secure_dir.clear();
  return robot;
}

namespace {
fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}
}  // namespace

std::string ResolveProfileFile(const std::string& profile) {
  if (profile.empty()) throw std::runtime_error("DDS profile name is empty");
  const bool is_path =
      profile.find('/') != std::string::npos || fs::path(profile).extension() == ".xml";
  if (is_path) {
    if (fs::is_regular_file(profile)) return fs::absolute(profile).string();
    throw std::runtime_error("DDS profile file '" + profile + "' does not exist");
  }
  std::vector<fs::path> dirs;
  if (const char* dir = std::getenv("QUADMPC_PROFILES_DIR"); dir != nullptr && *dir) {
    dirs.emplace_back(dir);
  }
  if (const fs::path exe_dir = ExecutableDir(); !exe_dir.empty()) {
    dirs.push_back(exe_dir / ".." / "share" / "quadmpc" / "profiles");
  }
  dirs.emplace_back(QUADMPC_SOURCE_PROFILES_DIR);
  std::string searched;
  for (const fs::path& dir : dirs) {
    const fs::path file = dir / (profile + ".xml");
    if (fs::is_regular_file(file)) return fs::canonical(file).string();
    searched += "\n  " + file.string();
  }
  throw std::runtime_error("DDS profile '" + profile + "' not found; searched:" + searched);
}

}  // namespace quadmpc::dds
