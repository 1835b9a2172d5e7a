// An operator's e-stop for the bridge's fault test: publishes one EStop (engaged or
// cleared, source "bridge_test") on quadmpc/estop once a reader is matched, waits until
// it is acknowledged, and exits.
//
//   estop_publisher DOMAIN engage|clear
// Exit: 0 sent and acknowledged, 1 no reader or no acknowledgement within 10 s, 2 bad
// arguments, 3 refused: the participant or its EStop writer could not be made (under the
// secure profile: an identity without the grant to publish quadmpc/estop); the reason
// is printed.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>

#include "idl/dds/participant.h"

namespace {

/// Sends one EStop once a reader is matched and waits for its acknowledgement.
int Publish(quadmpc::dds::Writer<quadmpc::msg::EStop>& writer, bool engage) {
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

}  // namespace

int main(int argc, char** argv) {
  const bool engage = argc == 3 && std::strcmp(argv[2], "engage") == 0;
  if (argc != 3 || (!engage && std::strcmp(argv[2], "clear") != 0)) {
    std::fprintf(stderr, "usage: estop_publisher DOMAIN engage|clear\n");
    return 2;
  }
  quadmpc::dds::DdsOptions options = quadmpc::dds::DdsOptions::FromEnvironment("teleop");
  options.domain = std::atoi(argv[1]);
  std::optional<quadmpc::dds::Participant> participant;
  std::optional<quadmpc::dds::Writer<quadmpc::msg::EStop>> writer;
  try {
    participant.emplace(options, "estop_publisher");
    writer.emplace(participant->MakeWriter<quadmpc::msg::EStop>());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "estop_publisher: refused: %s\n", e.what());
    return 3;
  }
  return Publish(*writer, engage);
}
