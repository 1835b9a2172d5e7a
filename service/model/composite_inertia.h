// Composite rigid-body mass properties of the whole robot at a joint configuration:
// the single rigid body the MPC models (DESIGN.md §1). The trunk-only inertia is about
// 10x too small for that model; use this instead.
//
//   m = sum m_i,  p_BCom = sum m_i c_i / m,
//   I_Com_B = sum [ R_i I_i R_i^T + m_i (|d_i|^2 1 - d_i d_i^T) ],  d_i = c_i - p_BCom
// over the trunk and the 12 leg bodies (each with its lumped fixed links), c_i and R_i
// from the URDF chain (EvaluateLegChain). A1 at hip 0, thigh 0.8, calf -1.6:
// m = 13.74 kg, I_Com_B ~ diag(0.152, 0.369, 0.388) kg m^2.
//
// Does not allocate; reentrant. Non-finite q gives non-finite output (no check here).
#pragma once

#include <Eigen/Core>

#include "service/model/robot_description.h"

namespace quadmpc::model {

/// The robot as one rigid body, in the trunk frame B.
struct CompositeInertia {
  double mass = 0.0;                                  ///< total mass, kg
  Eigen::Vector3d p_BCom = Eigen::Vector3d::Zero();   ///< whole-robot COM in B, m
  Eigen::Matrix3d I_Com_B = Eigen::Matrix3d::Zero();  ///< inertia about that COM, axes of B, kg m^2
};

/// Composite mass, COM and inertia at joint angles q (12, index 3*leg + role, rad).
CompositeInertia CompositeRigidBody(const RobotDescription& desc, const JointVector& q);

}  // namespace quadmpc::model
