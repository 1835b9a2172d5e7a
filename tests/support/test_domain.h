// A DDS domain id for one test process: $QUADMPC_TEST_DOMAIN when set, else random in
// [1, 232], so parallel test runs never cross-talk. Tests always use the loopback profile.
#pragma once

#include <cstdlib>
#include <random>
#include <string>

namespace quadmpc::testing {

inline int TestDomainId() {
  static const int domain = [] {
    if (const char* env = std::getenv("QUADMPC_TEST_DOMAIN"); env != nullptr && *env) {
      return std::atoi(env);
    }
    std::random_device rd;
    return static_cast<int>(1 + rd() % 232);
  }();
  return domain;
}

}  // namespace quadmpc::testing
