// A reader of quadmpc/bridge_status for the bridge's fault test: every BridgeStatus it
// takes becomes one line of LOG, "wall=<unix s> seq=... session=... mode=... states=...
// wrong_size=... bad_crc=... bad_flag=... received=... rejected=... clamped=...
// position_clamps=... torque_clamps=... velocity_clamps=... gain_clamps=... sent=...
// damping=... stale_trips=... estops=... soft_starts=... dry_run=...", where wall is this
// process's clock when it took the sample (the test lines it up with its injections).
//
//   bridge_status_listener DOMAIN LOG
// Runs until SIGINT or SIGTERM. Exit: 0, 1 when LOG cannot be written, 2 bad arguments.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "idl/dds/participant.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

const char* ModeName(quadmpc::msg::BridgeMode mode) {
  switch (mode) {
    case quadmpc::msg::BRIDGE_WAITING:
      return "waiting";
    case quadmpc::msg::BRIDGE_SOFT_START:
      return "soft_start";
    case quadmpc::msg::BRIDGE_ACTIVE:
      return "active";
    case quadmpc::msg::BRIDGE_STALE:
      return "stale";
    case quadmpc::msg::BRIDGE_ESTOP:
      return "estop";
  }
  return "unknown";
}

double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void WriteLine(const quadmpc::msg::BridgeStatus& s, std::FILE* log) {
  const auto u = [](unsigned long long v) { return v; };
  std::fprintf(log,
               "wall=%.6f seq=%llu session=%08x mode=%s states=%llu wrong_size=%llu bad_crc=%llu "
               "bad_flag=%llu received=%llu rejected=%llu clamped=%llu position_clamps=%llu "
               "torque_clamps=%llu velocity_clamps=%llu gain_clamps=%llu sent=%llu damping=%llu "
               "stale_trips=%u estops=%u soft_starts=%u dry_run=%d\n",
               WallNow(), u(s.seq()), s.session(), ModeName(s.mode()), u(s.states_received()),
               u(s.packets_wrong_size()), u(s.packets_bad_crc()), u(s.packets_bad_flag()),
               u(s.commands_received()), u(s.commands_rejected()), u(s.commands_clamped()),
               u(s.position_clamps()), u(s.torque_clamps()), u(s.velocity_clamps()),
               u(s.gain_clamps()), u(s.commands_sent()), u(s.damping_sent()), s.stale_trips(),
               s.estop_engagements(), s.soft_starts(), s.dry_run() ? 1 : 0);
  std::fflush(log);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bridge_status_listener DOMAIN LOG\n");
    return 2;
  }
  std::FILE* log = std::fopen(argv[2], "w");
  if (log == nullptr) {
    std::fprintf(stderr, "bridge_status_listener: cannot write %s\n", argv[2]);
    return 1;
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  quadmpc::dds::DdsOptions options = quadmpc::dds::DdsOptions::FromEnvironment("monitor");
  options.domain = std::atoi(argv[1]);
  quadmpc::dds::Participant participant(options, "bridge_status_listener");
  quadmpc::dds::EndpointOptions keep;
  keep.depth = 64;  // 6 s of status at 10 Hz: a descheduled listener still sees each one
  auto reader = participant.MakeReader<quadmpc::msg::BridgeStatus>(keep);
  quadmpc::msg::BridgeStatus status;
  while (!g_stop) {
    if (!reader.WaitForData(std::chrono::milliseconds(100))) continue;
    while (reader.Take(&status)) WriteLine(status, log);
  }
  std::fclose(log);
  return 0;
}
