// The one translation unit that converts between the generated DDS types (idl/) and the
// controller core's plain structs (service/control). Nothing else in the service knows
// both. Conversions are total: every enum value maps, nothing throws or allocates.
#pragma once

#include "idl/controller_status.h"
#include "idl/foot_forces.h"
#include "idl/gait_command.h"
#include "idl/joint_command.h"
#include "idl/robot_state.h"
#include "idl/sensor_state.h"
#include "service/control/command.h"
#include "service/control/command_authority.h"
#include "service/control/locomotion_controller.h"
#include "service/control/robot_state.h"
#include "service/control/state_gate.h"
#include "service/estimation/estimator_report.h"

namespace quadmpc::node {

/// RobotState → the core sample (seq, time, pose, twist, joints, contacts, and the
/// fields only checked: body rate, torques, foot forces, IMU). Non-finite values are
/// copied as they are: the core's StateGate rejects them.
void ToCore(const msg::RobotState& in, control::RobotStateSample* out);

/// SensorState → the estimator's sample. Non-finite values are copied as they are: the
/// border (StateGate) rejects them before the estimator sees them.
void ToCore(const msg::SensorState& in, estimation::SensorSample* out);

/// GaitCommand → the core command. body_height <= 0 means `default_height`;
/// step_height and gait_period <= 0 mean the controller's defaults. An enum value
/// outside the contract's range maps to the safe choice (mode damp, gait stand).
void ToCore(const msg::GaitCommand& in, double default_height, control::LocomotionCommand* out);

/// GaitCommand.source → the core's kind. Precondition: a value of the enum (CheckCommand).
control::SourceKind ToCore(msg::CommandSource source);
msg::CommandSource ToMessage(control::SourceKind kind);

/// Command authority, e-stop latch and lease as the node keeps them (ControllerStatus).
struct AuthorityReport {
  bool held = false;                                         ///< An operator holds authority.
  control::SourceKind source = control::SourceKind::kOther;  ///< Its kind.
  std::uint32_t id = 0;                                      ///< Short id of its writer (0 = none).
  std::uint64_t changes = 0;   ///< Times authority passed to another writer.
  std::uint64_t ignored = 0;   ///< GaitCommands ignored (not the owner, or e-stop latched).
  bool lease_expired = false;  ///< Slowing to a stand after the owner's lease lapsed.
  std::uint64_t lease_expirations = 0;
  bool estop_latched = false;
  std::uint64_t estops_engaged = 0;
  std::uint64_t estops_cleared = 0;
};

/// Fields the node adds to the controller's status.
struct NodeCounters {
  AuthorityReport authority;             ///< Who commands; e-stop; lease.
  std::uint32_t stale_state_events = 0;  ///< Times the state stream went stale.
  /// The border's verdicts (StateGate): the current reason and the counts per reason.
  control::Rejection rejection = control::Rejection::kNone;
  std::array<std::uint64_t, control::kNumRejections> rejections{};
  std::uint64_t rejected_states = 0;    ///< Their total.
  std::uint32_t commands_refused = 0;   ///< Times the motor layer's rejected count rose.
  std::uint32_t commands_rejected = 0;  ///< GaitCommands refused at the border (CheckCommand).
  std::uint32_t clamped_commands = 0;   ///< GaitCommands clamped to the limits.
  bool refusing = false;                ///< The motor layer refuses our commands now.
  std::uint32_t mpc_late = 0;           ///< MPC requests overwritten before solved.
  bool stale = false;                   ///< The state stream is stale now.
  bool estimator_diverged = false;      ///< The state estimate diverged on this sample.
  bool command_clamped = false;         ///< The last command was clamped.
};

void ToMessage(const control::ControllerOutput& out, std::uint64_t seq, std::uint64_t state_seq,
               double stamp, msg::JointCommand* joint, msg::FootForces* forces);

/// `applied`: the command after clamping; `state`: the latest sample the controller stepped
/// on (the estimate, or the RobotState as received), for the measured velocities (heading
/// frame) and the estimation fields; `estimator`: the estimator's report.
void ToMessage(const control::ControllerOutput& out, const control::LocomotionCommand& applied,
               const control::RobotStateSample& state, const estimation::EstimatorReport& estimator,
               msg::Mode commanded_mode, const NodeCounters& counters, std::uint64_t seq,
               std::uint64_t state_seq, double stamp, msg::ControllerStatus* status);

}  // namespace quadmpc::node
