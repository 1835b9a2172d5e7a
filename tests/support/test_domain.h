// A DDS domain id for one test process: $QUADMPC_TEST_DOMAIN when set, else a random one
// in [1, 232] that no other quadmpc run on this machine holds, so parallel test runs never
// cross-talk. Held by an exclusive lock on <tmp>/quadmpc-domain-<d>.lock until the process
// ends, the same lock clients/demo/dds_domain.py takes for the demo and the closed-loop
// tests. Tests always use the loopback profile.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmpc::testing {

inline int TestDomainId() {
  static const int domain = [] {
    if (const char* env = std::getenv("QUADMPC_TEST_DOMAIN"); env != nullptr && *env) {
      return std::atoi(env);
    }
    std::vector<int> candidates(232);
    std::iota(candidates.begin(), candidates.end(), 1);
    std::random_device rd;
    std::mt19937 rng(rd());
    std::shuffle(candidates.begin(), candidates.end(), rng);
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    for (const int d : candidates) {
      const std::string path = (dir / ("quadmpc-domain-" + std::to_string(d) + ".lock")).string();
      const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the claim lasts
      close(fd);
    }
    throw std::runtime_error("every DDS domain 1..232 is held by another quadmpc run");
  }();
  return domain;
}

}  // namespace quadmpc::testing
