// The per-topic part of the DDS contract (DESIGN.md §4): topic name and QoS of each
// message type. `TopicTraits<T>` maps a generated type to its topic.
//
// | topic                      | reliability | durability      | history     |
// |----------------------------|-------------|-----------------|-------------|
// | quadmpc/robot_state        | reliable    | volatile        | keep last 1 |
// | quadmpc/gait_command       | reliable    | transient local | keep last 1 |
// | quadmpc/joint_command      | reliable    | volatile        | keep last 1 |
// | quadmpc/foot_forces        | best effort | volatile        | keep last 1 |
// | quadmpc/controller_status  | reliable    | transient local | keep last 1 |
//
// A best-effort reader matches a reliable writer, so a client that does not care about
// every state sample may ask for best effort (Reader options).
#pragma once

#include "idl/controller_statusPubSubTypes.h"
#include "idl/foot_forcesPubSubTypes.h"
#include "idl/gait_commandPubSubTypes.h"
#include "idl/joint_commandPubSubTypes.h"
#include "idl/robot_statePubSubTypes.h"

namespace quadmpc::dds {

struct TopicQos {
  bool reliable;
  bool transient_local;
  int depth;
};

template <class T>
struct TopicTraits;

template <>
struct TopicTraits<msg::RobotState> {
  using PubSubType = msg::RobotStatePubSubType;
  static constexpr const char* kName = "quadmpc/robot_state";
  static constexpr TopicQos kQos{true, false, 1};
};
template <>
struct TopicTraits<msg::GaitCommand> {
  using PubSubType = msg::GaitCommandPubSubType;
  static constexpr const char* kName = "quadmpc/gait_command";
  static constexpr TopicQos kQos{true, true, 1};
};
template <>
struct TopicTraits<msg::JointCommand> {
  using PubSubType = msg::JointCommandPubSubType;
  static constexpr const char* kName = "quadmpc/joint_command";
  static constexpr TopicQos kQos{true, false, 1};
};
template <>
struct TopicTraits<msg::FootForces> {
  using PubSubType = msg::FootForcesPubSubType;
  static constexpr const char* kName = "quadmpc/foot_forces";
  static constexpr TopicQos kQos{false, false, 1};
};
template <>
struct TopicTraits<msg::ControllerStatus> {
  using PubSubType = msg::ControllerStatusPubSubType;
  static constexpr const char* kName = "quadmpc/controller_status";
  static constexpr TopicQos kQos{true, true, 1};
};

}  // namespace quadmpc::dds
