// An operator's e-stop for the bridge's fault test: publishes one EStop (engaged or
// cleared, source "bridge_test") on quadmpc/estop once a reader is matched, waits until
// it is acknowledged, and exits.
//
//   estop_publisher DOMAIN engage|clear
// Exit: 0 sent and acknowledged, 1 no reader or no acknowledgement within 10 s, 2 bad
// arguments.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "idl/dds/participant.h"

int main(int argc, char** argv) {
  const bool engage = argc == 3 && std::strcmp(argv[2], "engage") == 0;
  if (argc != 3 || (!engage && std::strcmp(argv[2], "clear") != 0)) {
    std::fprintf(stderr, "usage: estop_publisher DOMAIN engage|clear\n");
    return 2;
  }
  quadmpc::dds::DdsOptions options = quadmpc::dds::DdsOptions::FromEnvironment("teleop");
  options.domain = std::atoi(argv[1]);
  quadmpc::dds::Participant participant(options, "estop_publisher");
  auto writer = participant.MakeWriter<quadmpc::msg::EStop>();
  if (!writer.WaitForMatch(std::chrono::seconds(10))) {
    std::fprintf(stderr, "estop_publisher: no EStop reader within 10 s\n");
    return 1;
  }
  quadmpc::msg::EStop stop;
  stop.seq(1);
  stop.source("bridge_test");
  stop.engaged(engage);
  if (!writer.Write(stop)) {
    std::fprintf(stderr, "estop_publisher: write failed\n");
    return 1;
  }
  const eprosima::fastrtps::Duration_t ten_seconds(10, 0);
  if (writer.get()->wait_for_acknowledgments(ten_seconds) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "estop_publisher: not acknowledged within 10 s\n");
    return 1;
  }
  std::printf("estop_publisher: %s\n", engage ? "engaged" : "cleared");
  return 0;
}
