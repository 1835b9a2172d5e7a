// The per-topic part of the DDS contract (DESIGN.md §4): topic name and QoS of each
// message type. `TopicTraits<T>` maps a generated type to its topic.
//
// | topic                      | reliability | durability      | writer history | reader history |
// |----------------------------|-------------|-----------------|----------------|----------------|
// | quadmpc/robot_state        | reliable    | volatile        | keep last 1000 | keep last 1    |
// | quadmpc/sensor_state       | reliable    | volatile        | keep last 1000 | keep last 1    |
// | quadmpc/gait_command       | reliable    | transient local | keep last 1    | keep last 32   |
// | quadmpc/joint_command      | reliable    | volatile        | keep last 1000 | keep last 1    |
// | quadmpc/foot_forces        | reliable    | volatile        | keep last 1000 | keep last 1    |
// | quadmpc/controller_status  | reliable    | transient local | keep last 1000 | keep last 1    |
// | quadmpc/estop              | reliable    | transient local | keep last 1    | keep last 8    |
// | quadmpc/bridge_status      | reliable    | transient local | keep last 1    | keep last 1    |
//
// Why these depths:
// - Readers that act on data (the service, the sim, the teleop) want the newest sample:
//   keep last 1. A recorder that must not lose samples (the mission runner) asks for keep
//   all (EndpointOptions::keep_all): its history then holds everything delivered until it
//   takes it, however far behind it runs.
// - Writers keep the last 1000 samples (2 s at 500 Hz) so that a sample lost on the way
//   can still be repaired for a reader that lags: a recorder starved of the CPU for a
//   few tenths of a second overflows its socket's receive buffer, and asks for the
//   samples again once it runs (64 was too few on a loaded machine: 71 of 3501 states
//   lost). A keep-last writer never blocks: a slow reader cannot slow the control loop,
//   it can only lose samples older than that (which the recorder then counts as lost).
// - The service queues GaitCommands by apply_at, so its reader keeps 32: a mission may
//   publish its schedule ahead (the mission runner's writer keeps 32 too).
// - An EStop reader keeps 8 so that an engage and a clear from two operators in one tick
//   are both seen; each writer keeps its last (a late joiner learns a stop in force).
// A best-effort reader matches a reliable writer, so a client that does not care about
// every sample may ask for best effort (EndpointOptions::best_effort).
#pragma once

#include "idl/bridge_statusPubSubTypes.h"
#include "idl/controller_statusPubSubTypes.h"
#include "idl/estopPubSubTypes.h"
#include "idl/foot_forcesPubSubTypes.h"
#include "idl/gait_commandPubSubTypes.h"
#include "idl/joint_commandPubSubTypes.h"
#include "idl/robot_statePubSubTypes.h"
#include "idl/sensor_statePubSubTypes.h"

namespace quadmpc::dds {

struct TopicQos {
  bool reliable;
  bool transient_local;
  int writer_depth;  ///< Keep-last depth of writers (unless EndpointOptions::depth).
  int reader_depth;  ///< Keep-last depth of readers (unless EndpointOptions says otherwise).
};

/// Writer history of the streams: samples kept for repair (2 s at 500 Hz).
constexpr int kStreamRepairDepth = 1000;
/// GaitCommands a reader keeps (the service's queue of scheduled commands).
constexpr int kCommandQueueDepth = 32;

template <class T>
struct TopicTraits;

template <>
struct TopicTraits<msg::RobotState> {
  using PubSubType = msg::RobotStatePubSubType;
  static constexpr const char* kName = "quadmpc/robot_state";
  static constexpr TopicQos kQos{true, false, kStreamRepairDepth, 1};
};
template <>
struct TopicTraits<msg::SensorState> {
  using PubSubType = msg::SensorStatePubSubType;
  static constexpr const char* kName = "quadmpc/sensor_state";
  static constexpr TopicQos kQos{true, false, kStreamRepairDepth, 1};
};
template <>
struct TopicTraits<msg::GaitCommand> {
  using PubSubType = msg::GaitCommandPubSubType;
  static constexpr const char* kName = "quadmpc/gait_command";
  static constexpr TopicQos kQos{true, true, 1, kCommandQueueDepth};
};
template <>
struct TopicTraits<msg::JointCommand> {
  using PubSubType = msg::JointCommandPubSubType;
  static constexpr const char* kName = "quadmpc/joint_command";
  static constexpr TopicQos kQos{true, false, kStreamRepairDepth, 1};
};
template <>
struct TopicTraits<msg::FootForces> {
  using PubSubType = msg::FootForcesPubSubType;
  static constexpr const char* kName = "quadmpc/foot_forces";
  static constexpr TopicQos kQos{true, false, kStreamRepairDepth, 1};
};
template <>
struct TopicTraits<msg::ControllerStatus> {
  using PubSubType = msg::ControllerStatusPubSubType;
  static constexpr const char* kName = "quadmpc/controller_status";
  static constexpr TopicQos kQos{true, true, kStreamRepairDepth, 1};
};
template <>
struct TopicTraits<msg::EStop> {
  using PubSubType = msg::EStopPubSubType;
  static constexpr const char* kName = "quadmpc/estop";
  static constexpr TopicQos kQos{true, true, 1, 8};
};
template <>
struct TopicTraits<msg::BridgeStatus> {
  using PubSubType = msg::BridgeStatusPubSubType;
  static constexpr const char* kName = "quadmpc/bridge_status";
  static constexpr TopicQos kQos{true, true, 1, 1};
};

}  // namespace quadmpc::dds
