// A second, broken writer of quadmpc/joint_command, for the bridge's fault test: it takes
// the service's newest JointCommand and publishes COUNT corrupted copies of it of each
// kind, 10 ms apart, then exits:
//   nan (tau_ff NaN) and negative_kp (kp −5): the bridge must drop them (rejected);
//   q_far (q_des 10 rad) and tau_big (tau_ff 200 N·m): it must clamp them.
//
//   command_injector DOMAIN COUNT
// Exit: 0 sent, 1 no service command or no reader within 10 s, 2 bad arguments.
#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "idl/dds/participant.h"

namespace {

using quadmpc::msg::JointCommand;
/// seq of our commands, far above any service's: how we tell our own samples apart.
constexpr std::uint64_t kOwnSeq = 1'000'000'000'000ULL;

void Corrupt(int kind, JointCommand* c) {
  switch (kind) {
    case 0:
      c->tau_ff()[2] = std::numeric_limits<double>::quiet_NaN();
      break;
    case 1:
      c->kp()[4] = -5.0;
      break;
    case 2:
      c->q_des()[0] = 10.0;
      break;
    default:
      c->tau_ff()[7] = 200.0;
      break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: command_injector DOMAIN COUNT\n");
    return 2;
  }
  quadmpc::dds::DdsOptions options = quadmpc::dds::DdsOptions::FromEnvironment("service");
  options.domain = std::atoi(argv[1]);
  const int count = std::atoi(argv[2]);
  quadmpc::dds::Participant participant(options, "command_injector");
  auto reader = participant.MakeReader<JointCommand>();
  auto writer = participant.MakeWriter<JointCommand>();
  JointCommand newest;
  if (!reader.WaitForData(std::chrono::seconds(10)) || !reader.TakeLatest(&newest)) {
    std::fprintf(stderr, "command_injector: no JointCommand within 10 s\n");
    return 1;
  }
  // Samples written before the bridge's reader matched would be lost (volatile).
  if (!writer.WaitForMatch(std::chrono::seconds(10))) {
    std::fprintf(stderr, "command_injector: no JointCommand reader matched within 10 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  int sent = 0;
  JointCommand taken;
  for (int kind = 0; kind < 4; ++kind) {
    for (int i = 0; i < count; ++i) {
      // Our own writes come back to our reader: copy only the service's commands.
      while (reader.Take(&taken)) {
        if (taken.seq() < kOwnSeq) newest = taken;
      }
      JointCommand bad = newest;
      bad.seq(kOwnSeq + static_cast<std::uint64_t>(sent));
      Corrupt(kind, &bad);
      sent += writer.Write(bad);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::printf("command_injector: sent %d corrupted commands\n", sent);
  return sent == 4 * count ? 0 : 1;
}
