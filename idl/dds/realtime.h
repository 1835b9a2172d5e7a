// Real-time scheduling of a participant's process (DESIGN.md §5): SCHED_FIFO priority,
// locked memory, CPU affinity.
//
// Apply it at the start of main, before the Participant is created: the priority and the
// affinity are set on the calling thread, and every thread started afterwards (the
// middleware's receive and event threads, a worker) inherits them, so the state that
// wakes the loop is not left waiting behind other programs either.
//
// What is not permitted is reported, one line per part, and the program goes on without
// it (a robot that runs a little less deterministically beats one that does not start).
// A SCHED_FIFO thread that never blocks would starve everything below it on its CPU; our
// loops sleep or wait every period, and, as a guard, ApplyRealTime sets RLIMIT_RTTIME so
// that a thread which runs runaway_cpu_s (0.5 s) without blocking is killed by the kernel
// (SIGXCPU at the soft limit, SIGKILL at the hard one).
#pragma once

#include <string>
#include <vector>

namespace quadmpc::dds {

struct RealTimeOptions {
  /// SCHED_FIFO priority, in [1, 99]; 0 = the default time-sharing scheduler.
  int priority = 0;
  /// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults once running.
  bool lock_memory = false;
  /// Run on this CPU only (sched_setaffinity), >= 0; -1 = any CPU.
  int cpu = -1;
  /// CPU time a SCHED_FIFO thread may use without blocking before the kernel stops it
  /// (RLIMIT_RTTIME soft limit; the hard one twice that) [s], in [0.1, 60]. The loops
  /// block every period; a recorder that formats its whole log at the end needs more.
  double runaway_cpu_s = 0.5;

  /// One message per bad field ("rt_priority must be in [0, 99], got 120"); empty if valid.
  std::vector<std::string> Validate() const;
  bool any() const { return priority > 0 || lock_memory || cpu >= 0; }
};

/// The default RealTimeOptions::runaway_cpu_s [s].
inline constexpr double kRunawayCpuS = RealTimeOptions{}.runaway_cpu_s;

/// Applies `options` to the calling thread and the process (see the header comment).
/// Returns one line per part that failed, naming the call, the errno and how to allow it
/// ("... not permitted (EPERM): allow it with ulimit -r 80 / rtprio in limits.conf, or
/// CAP_SYS_NICE; running without it"); empty when everything applied. Never throws.
std::vector<std::string> ApplyRealTime(const RealTimeOptions& options);

/// What is in force for the calling thread: "SCHED_FIFO 80, memory locked, CPU 1" or
/// "SCHED_OTHER, memory pageable, CPUs 0-1".
std::string DescribeRealTime();

/// Lowers the calling thread's SCHED_FIFO priority by `steps` (not below 1); does nothing
/// under another policy. For helper threads that must yield to the control loop. False if
/// the call failed (the thread keeps its priority).
[[nodiscard]] bool LowerRealTimePriority(int steps);

}  // namespace quadmpc::dds
