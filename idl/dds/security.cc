#include "idl/dds/security.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace quadmpc::dds {
namespace fs = std::filesystem;

std::string DefaultSecureDir() {
  if (const char* dir = std::getenv("QUADMPC_SECURE_DIR"); dir != nullptr && *dir) return dir;
  if (const char* config = std::getenv("XDG_CONFIG_HOME"); config != nullptr && *config) {
    return (fs::path(config) / "quadmpc" / "secure").string();
  }
  const char* home = std::getenv("HOME");
  return (fs::path(home != nullptr ? home : "") / ".config" / "quadmpc" / "secure").string();
}

namespace {
bool IsRoleName(const std::string& role) {
  if (role.empty()) return false;
  for (const char c : role) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  }
  return true;
}
}  // namespace

SecurityFiles FindSecurityFiles(const std::string& dir_or_empty, const std::string& role) {
  if (!IsRoleName(role)) {
    throw std::runtime_error(
        "DDS Security: the role must be a name of [a-z0-9_-] (sim, service, "
        "teleop, mission, monitor; QUADMPC_ROLE), got '" +
        role + "'");
  }
  const fs::path dir = fs::absolute(dir_or_empty.empty() ? DefaultSecureDir() : dir_or_empty);
  const SecurityFiles files{(dir / "ca_cert.pem").string(), (dir / (role + "_cert.pem")).string(),
                            (dir / (role + "_key.pem")).string(), (dir / "governance.p7s").string(),
                            (dir / "permissions.p7s").string()};
  for (const std::string* file : {&files.ca_certificate, &files.certificate, &files.private_key,
                                  &files.governance, &files.permissions}) {
    if (!fs::is_regular_file(*file)) {
      throw std::runtime_error("DDS Security: role '" + role + "' needs " + *file +
                               ", which does not exist (make the material with ./quadmpc secure "
                               "init [DIR]; choose DIR with QUADMPC_SECURE_DIR)");
    }
  }
  return files;
}

void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastrtps::rtps::PropertyPolicy* policy) {
  auto& p = policy->properties();
  const auto add = [&p](const char* name, const std::string& value) {
    p.emplace_back(name, value);
  };
  const auto uri = [](const std::string& path) { return "file://" + path; };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.ca_certificate));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.ca_certificate));
  add("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace quadmpc::dds
