#include "idl/dds/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace quadmpc::dds {
namespace {

std::atomic<bool> g_memory_locked{false};

std::string ErrnoName(int error) {
  switch (error) {
    case EPERM:
      return "EPERM";
    case ENOMEM:
      return "ENOMEM";
    case EINVAL:
      return "EINVAL";
    case EAGAIN:
      return "EAGAIN";
    default:
      return "errno " + std::to_string(error);
  }
}

/// "0-1,3" for the CPUs in `set`.
std::string CpuList(const cpu_set_t& set) {
  std::string out;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &set)) continue;
    int last = cpu;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    if (!out.empty()) out += ",";
    out += std::to_string(cpu);
    if (last > cpu) out += "-" + std::to_string(last);
    cpu = last;
  }
  return out.empty() ? "none" : out;
}

std::string SetPriority(int priority, double runaway_cpu_s, std::vector<std::string>* failures) {
  // The guard first: a SCHED_FIFO thread that spins is stopped by the kernel.
  const rlim_t runaway_us = static_cast<rlim_t>(runaway_cpu_s * 1e6);
  rlimit rttime{runaway_us, 2 * runaway_us};
  rlimit current{};
  if (getrlimit(RLIMIT_RTTIME, &current) == 0 && current.rlim_max != RLIM_INFINITY &&
      current.rlim_max < rttime.rlim_max) {
    rttime.rlim_max = current.rlim_max;
    rttime.rlim_cur = std::min(rttime.rlim_cur, current.rlim_max);
  }
  if (setrlimit(RLIMIT_RTTIME, &rttime) != 0) {
    failures->push_back("RLIMIT_RTTIME not set (" + ErrnoName(errno) +
                        "): a thread that spun under SCHED_FIFO would not be stopped");
  }
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error == 0) return "";
  std::string text = "SCHED_FIFO priority " + std::to_string(priority) + " not permitted (" +
                     ErrnoName(error) + ")";
  if (error == EPERM) {
    text += ": allow it with `ulimit -r " + std::to_string(priority) +
            "` (rtprio in /etc/security/limits.conf), CAP_SYS_NICE (setcap cap_sys_nice+ep "
            "<program>) or as root; in a container add --cap-add=SYS_NICE";
  }
  return text + "; running on the default scheduler";
}

std::string LockMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    g_memory_locked = true;
    return "";
  }
  const int error = errno;
  std::string text = "mlockall not permitted (" + ErrnoName(error) + ")";
  if (error == EPERM || error == ENOMEM) {
    rlimit limit{};
    getrlimit(RLIMIT_MEMLOCK, &limit);
    text += limit.rlim_cur == RLIM_INFINITY
                ? std::string(":")
                : ": the locked-memory limit is " + std::to_string(limit.rlim_cur / 1024) + " kB;";
    text +=
        " allow it with `ulimit -l unlimited` (memlock in /etc/security/limits.conf) or "
        "CAP_IPC_LOCK";
  }
  return text + "; memory stays pageable";
}

std::string SetCpu(int cpu) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  sched_getaffinity(0, sizeof(allowed), &allowed);
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu < CPU_SETSIZE) CPU_SET(cpu, &set);
  const int error =
      cpu < CPU_SETSIZE ? pthread_setaffinity_np(pthread_self(), sizeof(set), &set) : EINVAL;
  if (error == 0) return "";
  return "CPU affinity " + std::to_string(cpu) + " refused (" + ErrnoName(error) +
         "): this process may run on CPUs " + CpuList(allowed) + "; running on any of them";
}

}  // namespace

std::vector<std::string> RealTimeOptions::Validate() const {
  std::vector<std::string> e;
  if (priority < 0 || priority > 99) {
    e.push_back("rt_priority must be in [0, 99] (0 = off), got " + std::to_string(priority));
  }
  if (cpu < -1) e.push_back("cpu must be >= 0 (-1 = any), got " + std::to_string(cpu));
  if (!(runaway_cpu_s >= 0.1 && runaway_cpu_s <= 60.0)) {
    e.push_back("runaway_cpu_s must be in [0.1, 60] s, got " + std::to_string(runaway_cpu_s));
  }
  return e;
}

std::vector<std::string> ApplyRealTime(const RealTimeOptions& options) {
  std::vector<std::string> failures;
  auto note = [&failures](std::string text) {
    if (!text.empty()) failures.push_back(std::move(text));
  };
  if (options.cpu >= 0) note(SetCpu(options.cpu));
  if (options.lock_memory) note(LockMemory());
  if (options.priority > 0) {
    note(SetPriority(options.priority, options.runaway_cpu_s, &failures));
  }
  return failures;
}

std::string DescribeRealTime() {
  int policy = SCHED_OTHER;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  std::string text = policy == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(param.sched_priority)
                     : policy == SCHED_RR ? "SCHED_RR " + std::to_string(param.sched_priority)
                                          : std::string("SCHED_OTHER");
  text += g_memory_locked ? ", memory locked" : ", memory pageable";
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) == 0) {
    text += (CPU_COUNT(&set) == 1 ? ", CPU " : ", CPUs ") + CpuList(set);
  }
  return text;
}

bool LowerRealTimePriority(int steps) {
  int policy = SCHED_OTHER;
  sched_param param{};
  if (pthread_getschedparam(pthread_self(), &policy, &param) != 0) return false;
  if (policy != SCHED_FIFO) return true;
  param.sched_priority = std::max(1, param.sched_priority - steps);
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

}  // namespace quadmpc::dds
