#include "service/model/composite_inertia.h"

#include "service/model/leg_kinematics.h"

namespace quadmpc::model {

CompositeInertia CompositeRigidBody(const RobotDescription& desc, const JointVector& q) {
  // Pass 1: every body's mass, COM and rotated central inertia in B.
  constexpr int kNumBodies = 1 + kNumJoints;
  double mass[kNumBodies];
  Eigen::Vector3d com[kNumBodies];
  Eigen::Matrix3d inertia[kNumBodies];
  const BodyInertia& trunk = desc.trunk_inertia();
  mass[0] = trunk.mass;
  com[0] = trunk.p_LCom;
  inertia[0] = trunk.I_Com_L;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegChainPoses poses = EvaluateLegChain(desc, leg, LegJoints(q, leg));
    for (int role = 0; role < kJointsPerLeg; ++role) {
      const BodyInertia& body = desc.leg(leg).bodies[role];
      const int i = 1 + JointIndex(leg, role);
      const Eigen::Matrix3d& R = poses.R_BL[role];
      mass[i] = body.mass;
      com[i] = poses.p_BL[role] + R * body.p_LCom;
      inertia[i].noalias() = R * body.I_Com_L * R.transpose();
    }
  }
  // Pass 2: total, COM, parallel-axis sum about the COM.
  CompositeInertia out;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumBodies; ++i) {
    out.mass += mass[i];
    first_moment += mass[i] * com[i];
  }
  out.p_BCom = out.mass > 0.0 ? Eigen::Vector3d(first_moment / out.mass) : Eigen::Vector3d::Zero();
  out.I_Com_B.setZero();
  for (int i = 0; i < kNumBodies; ++i) {
    const Eigen::Vector3d d = com[i] - out.p_BCom;
    out.I_Com_B += inertia[i];
    out.I_Com_B.noalias() +=
        mass[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

}  // namespace quadmpc::model
