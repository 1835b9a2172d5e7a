// Leg kinematics of a RobotDescription, as free functions (Pinocchio style).
//
// Analytic forward kinematics of one leg (offsets read from the URDF, joint axes
// s0*x, s1*y, s2*y with the signs s in LegDescription::axis_sign):
//   p_BF(q) = p_BH + Rx(s0 q0) [ p_HT + Ry(s1 q1) ( p_TC + Ry(s2 q2) p_CF ) ]
// where F is the foot sphere's centre and B the trunk frame. J = d p_BF / d q (3x3).
// EvaluateLegChain() is the general reference: it multiplies the URDF joint frames
// (any origin rotation, any axis) and gives every body's pose; use it to cross-check.
//
// Inputs: `leg` in [0, 4) (kFR, kFL, kRR, kRL), q_leg = (hip, thigh, calf) in rad.
// FK/Jacobian/chain are pure maths: a non-finite q gives a non-finite result (the state
// check at the border rejects non-finite measurements). InverseKinematics reports
// non-finite input as a status and never writes NaN.
// Nothing here allocates; every function is reentrant (the description is read only).
#pragma once

#include <array>

#include <Eigen/Core>

#include "service/model/robot_description.h"

namespace quadmpc::model {

/// Foot centre position p_BF in the trunk frame B, m (analytic).
Eigen::Vector3d FootPositionInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg);

/// Foot Jacobian J_B = d p_BF / d q_leg (3x3, column j for joint role j), m/rad.
/// Foot velocity in B relative to the trunk: v_BF = J_B qdot. For a ground-reaction force
/// f_B on the robot at the foot, the joint torques are tau = -J_B^T f_B.
Eigen::Matrix3d FootJacobianInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg);

/// Both at once (shares the trigonometry).
void FootPositionAndJacobianInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg, Eigen::Vector3d* p_BF,
                                   Eigen::Matrix3d* J_B);

/// Outcome of InverseKinematics.
enum class IkStatus {
  kOk,              ///< exact solution within the joint limits
  kOutOfReach,      ///< target not reachable by the chain: q_out points the leg at it
                    ///< (hip solved or clamped, knee stretched/folded as far as the limits
                    ///< allow, thigh aimed along the ray to the target), within the limits;
                    ///< for targets in the leg's sagittal plane that is the nearest
                    ///< reachable foot position (tested against a grid search)
  kJointLimit,      ///< reachable, but every exact solution violates a joint limit: q_out
                    ///< is the same projection (hip clamped, knee clamped, thigh re-aimed),
                    ///< within the limits
  kNonFiniteInput,  ///< target or seed not finite: q_out = seed clamped to the limits
                    ///< (or the middle of the range where the seed is not finite)
};
const char* ToString(IkStatus status);

/// Analytic inverse kinematics: q_out with FootPositionInBody(desc, leg, q_out) =
/// p_target_B. Of the (up to four) exact solutions (two hip branches x knee forward /
/// backward, angles wrapped by 2 pi) it returns one within the joint limits, the one
/// nearest q_seed when several are; q_seed (rad) also picks the branch when none is.
/// `q_out` must not be null. Does not allocate.
[[nodiscard]] IkStatus InverseKinematics(const RobotDescription& desc, int leg,
                                         const Eigen::Vector3d& p_target_B,
                                         const LegJointVector& q_seed, LegJointVector* q_out);

/// Poses of one leg's bodies in B, from the general URDF chain.
struct LegChainPoses {
  /// R_BL and p_BL of the hip, thigh and calf link frames (role order).
  std::array<Eigen::Matrix3d, kJointsPerLeg> R_BL;
  std::array<Eigen::Vector3d, kJointsPerLeg> p_BL;
  Eigen::Vector3d p_BF;  ///< foot centre in B
  Eigen::Matrix3d J_B;   ///< foot Jacobian from the joint axes: col j = a_j x (p_BF - o_j)
};

/// Reference evaluation of a leg from the URDF joint frames (JointDescription), valid
/// for any joint axes and frame rotations. Slower than the analytic functions.
LegChainPoses EvaluateLegChain(const RobotDescription& desc, int leg, const LegJointVector& q_leg);

/// Joint torques (hip, thigh, calf), N·m, that hold one leg's bodies (hip, thigh, calf
/// with foot) still against gravity with the trunk held: tau = dV/dq with
/// V(q) = -sum_c m_c g_B . p_c(q). g_B is gravity in the trunk frame, m/s^2 (R_WB^T
/// (0, 0, -9.81)). Add it to -J_B^T f_B so the foot pushes with f_B and the leg carries
/// itself. Uses the URDF chain (EvaluateLegChain); does not allocate.
LegJointVector LegGravityTorque(const RobotDescription& desc, int leg, const LegJointVector& q_leg,
                                const Eigen::Vector3d& g_B);

/// All four feet: column `leg` is FootPositionInBody(desc, leg, q.segment<3>(3 * leg)).
using FootPositions = Eigen::Matrix<double, 3, kNumLegs>;
FootPositions FootPositionsInBody(const RobotDescription& desc, const JointVector& q);

/// The leg's joint values inside q12 (index 3*leg + role).
inline LegJointVector LegJoints(const JointVector& q, int leg) {
  return q.segment<kJointsPerLeg>(kJointsPerLeg * leg);
}

}  // namespace quadmpc::model
