// idl/dds/realtime.h: SCHED_FIFO, mlockall and CPU affinity, and the one line that says
// what was refused and how to allow it. Each case runs in a forked child, so the test
// process keeps its own scheduling; refusals are made by dropping the capability (root
// could do everything) and setting the rlimit to zero.
#include "idl/dds/realtime.h"

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace quadmpc::dds {
namespace {

/// Runs `body` in a forked child; returns what it returned ("" = passed) or why it failed.
std::string InChild(const std::function<std::string()>& body) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(pipe_fds[0]);
    const std::string result = body();
    const ssize_t written = write(pipe_fds[1], result.data(), result.size());
    _exit(written == static_cast<ssize_t>(result.size()) ? 0 : 1);
  }
  close(pipe_fds[1]);
  std::string result;
  char buffer[512];
  ssize_t n = 0;
  while ((n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0) result.append(buffer, n);
  close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "child failed: " + result;
  return result;
}

/// Removes `capability` from this process's effective, permitted and inheritable sets.
bool DropCapability(int capability) {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  const __u32 bit = 1u << (capability % 32);
  __user_cap_data_struct& d = data[capability / 32];
  d.effective &= ~bit;
  d.permitted &= ~bit;
  d.inheritable &= ~bit;
  return syscall(SYS_capset, &header, data) == 0;
}

bool SetLimit(int resource, rlim_t value) {
  const rlimit limit{value, value};
  return setrlimit(resource, &limit) == 0;
}

int Policy(int* priority) {
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  *priority = param.sched_priority;
  return policy;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RealTimeOptions, ValidateNamesTheFieldAndTheValue) {
  RealTimeOptions ok;
  EXPECT_TRUE(ok.Validate().empty());
  EXPECT_FALSE(ok.any());
  RealTimeOptions bad;
  bad.priority = 120;
  bad.cpu = -2;
  const std::vector<std::string> e = bad.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(Contains(e[0], "rt_priority must be in [0, 99] (0 = off), got 120")) << e[0];
  EXPECT_TRUE(Contains(e[1], "cpu must be >= 0 (-1 = any), got -2")) << e[1];
  RealTimeOptions lock_only;
  lock_only.lock_memory = true;
  EXPECT_TRUE(lock_only.any());
}

TEST(ApplyRealTime, NothingAskedNothingChanged) {
  EXPECT_EQ(InChild([] {
              if (!ApplyRealTime(RealTimeOptions{}).empty()) return std::string("failures");
              int priority = 0;
              if (Policy(&priority) != SCHED_OTHER) return std::string("policy changed");
              return std::string();
            }),
            "");
}

TEST(ApplyRealTime, SchedFifoWhenPermittedWithARunawayGuard) {
  EXPECT_EQ(InChild([] {
              RealTimeOptions o;
              o.priority = 3;
              const std::vector<std::string> failures = ApplyRealTime(o);
              int priority = 0;
              const int policy = Policy(&priority);
              if (!failures.empty()) {  // not root / no CAP_SYS_NICE: the refusal must say so
                return Contains(failures[0], "not permitted") && policy == SCHED_OTHER
                           ? std::string()
                           : "unexpected: " + failures[0];
              }
              if (policy != SCHED_FIFO || priority != 3) return std::string("not SCHED_FIFO 3");
              if (DescribeRealTime().rfind("SCHED_FIFO 3", 0) != 0)
                return "described as " + DescribeRealTime();
              rlimit rttime{};
              getrlimit(RLIMIT_RTTIME, &rttime);
              if (rttime.rlim_cur != static_cast<rlim_t>(kRunawayCpuS * 1e6)) {
                return "RLIMIT_RTTIME " + std::to_string(rttime.rlim_cur);
              }
              // A thread started now inherits the policy; a helper can step below it.
              std::string thread_result;
              std::thread([&] {
                int p = 0;
                if (Policy(&p) != SCHED_FIFO || p != 3) thread_result = "thread did not inherit";
                if (!LowerRealTimePriority(1) || Policy(&p) != SCHED_FIFO || p != 2) {
                  thread_result = "not lowered to 2";
                }
              }).join();
              return thread_result;
            }),
            "");
}

TEST(ApplyRealTime, RefusedPriorityIsOneLineSayingHowToAllowIt) {
  const std::string result = InChild([] {
    if (!DropCapability(CAP_SYS_NICE) || !SetLimit(RLIMIT_RTPRIO, 0)) return std::string("setup");
    RealTimeOptions o;
    o.priority = 80;
    const std::vector<std::string> failures = ApplyRealTime(o);
    int priority = 0;
    if (Policy(&priority) != SCHED_OTHER) return std::string("policy changed although refused");
    return failures.size() == 1 ? failures[0] : "failures: " + std::to_string(failures.size());
  });
  EXPECT_TRUE(Contains(result, "SCHED_FIFO priority 80 not permitted (EPERM)")) << result;
  EXPECT_TRUE(Contains(result, "ulimit -r 80")) << result;
  EXPECT_TRUE(Contains(result, "rtprio in /etc/security/limits.conf")) << result;
  EXPECT_TRUE(Contains(result, "CAP_SYS_NICE")) << result;
  EXPECT_TRUE(Contains(result, "running on the default scheduler")) << result;
}

TEST(ApplyRealTime, RefusedMemoryLockNamesTheLimit) {
  const std::string result = InChild([] {
    if (!DropCapability(CAP_IPC_LOCK) || !SetLimit(RLIMIT_MEMLOCK, 64 * 1024))
      return std::string("setup");
    RealTimeOptions o;
    o.lock_memory = true;
    const std::vector<std::string> failures = ApplyRealTime(o);
    if (DescribeRealTime().find("memory pageable") == std::string::npos)
      return std::string("described as locked");
    return failures.size() == 1 ? failures[0] : "failures: " + std::to_string(failures.size());
  });
  EXPECT_TRUE(Contains(result, "mlockall not permitted")) << result;
  EXPECT_TRUE(Contains(result, "the locked-memory limit is 64 kB")) << result;
  EXPECT_TRUE(Contains(result, "ulimit -l unlimited")) << result;
  EXPECT_TRUE(Contains(result, "memory stays pageable")) << result;
}

TEST(ApplyRealTime, CpuAffinityAppliesAndAMissingCpuIsNamed) {
  EXPECT_EQ(InChild([] {
              cpu_set_t allowed;
              CPU_ZERO(&allowed);
              sched_getaffinity(0, sizeof(allowed), &allowed);
              RealTimeOptions o;
              o.cpu = 0;
              while (!CPU_ISSET(o.cpu, &allowed)) ++o.cpu;  // the first CPU we may use
              const std::vector<std::string> failures = ApplyRealTime(o);
              if (!failures.empty()) return failures[0];
              const std::string want = ", CPU " + std::to_string(o.cpu);
              return DescribeRealTime().find(want) != std::string::npos ? std::string()
                                                                        : DescribeRealTime();
            }),
            "");
  const std::string result = InChild([] {
    RealTimeOptions o;
    o.cpu = 1000;
    const std::vector<std::string> failures = ApplyRealTime(o);
    return failures.size() == 1 ? failures[0] : std::string("no failure");
  });
  EXPECT_TRUE(Contains(result, "CPU affinity 1000 refused (EINVAL): this process may run on CPUs "))
      << result;
  EXPECT_TRUE(Contains(result, "running on any of them")) << result;
}

}  // namespace
}  // namespace quadmpc::dds
