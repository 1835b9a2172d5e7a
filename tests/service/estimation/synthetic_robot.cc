#include "tests/service/estimation/synthetic_robot.h"

#include "service/model/leg_kinematics.h"

namespace quadmpc::estimation::testing {

const model::RobotDescription& A1() {
  static const model::RobotDescription robot =
      model::RobotDescription::FromUrdfFile(QUADMPC_SOURCE_DIR "/models/a1.urdf");
  return robot;
}

SyntheticRobot::SyntheticRobot(const TrunkState& trunk) : trunk_(trunk) {
  const model::LegJointVector stand(0.0, 0.8, -1.6);
  const Eigen::Matrix3d R = trunk_.q.toRotationMatrix();
  for (int leg = 0; leg < 4; ++leg) {
    foot_[leg] = trunk_.p + R * model::FootPositionInBody(A1(), leg, stand);
    foot_[leg].z() = A1().leg(leg).foot_radius;
    foot_v_[leg].setZero();
  }
}

model::LegJointVector SyntheticRobot::JointAngles(int leg, const Eigen::Vector3d& p,
                                                  const Eigen::Quaterniond& q) const {
  const Eigen::Vector3d p_BF = q.toRotationMatrix().transpose() * (foot_[leg] - p);
  model::LegJointVector angles;
  (void)model::InverseKinematics(A1(), leg, p_BF, model::LegJointVector(0.0, 0.8, -1.6), &angles);
  return angles;
}

Eigen::Matrix3d SyntheticRobot::CalfRotation(int leg, const Eigen::Vector3d& p,
                                             const Eigen::Quaterniond& q) const {
  const model::LegChainPoses chain = model::EvaluateLegChain(A1(), leg, JointAngles(leg, p, q));
  return q.toRotationMatrix() * chain.R_BL[2];
}

void SyntheticRobot::Advance(double dt) {
  const TrunkState before = trunk_;
  trunk_.p += dt * trunk_.v + 0.5 * dt * dt * trunk_.a;
  trunk_.v += dt * trunk_.a;
  const double angle = trunk_.w.norm() * dt;
  if (angle > 0) {
    trunk_.q = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, trunk_.w.normalized())) * trunk_.q)
                   .normalized();
  }
  for (int leg = 0; leg < 4; ++leg) {
    if (contact_[leg] && foot_v_[leg].isZero()) {
      // Rolls: the centre moves by (calf's turn) × (0, 0, r).
      const Eigen::AngleAxisd turn(CalfRotation(leg, trunk_.p, trunk_.q) *
                                   CalfRotation(leg, before.p, before.q).transpose());
      foot_[leg] +=
          (turn.angle() * turn.axis()).cross(Eigen::Vector3d(0, 0, A1().leg(leg).foot_radius));
    }
    foot_[leg] += dt * foot_v_[leg];
  }
}

SensorSample SyntheticRobot::Sense(std::uint64_t seq, double time) const {
  SensorSample s;
  s.seq = seq;
  s.time = time;
  const Eigen::Matrix3d R = trunk_.q.toRotationMatrix();
  s.imu_orientation = trunk_.q;
  s.imu_gyro = R.transpose() * trunk_.w;
  s.imu_accel = R.transpose() * (trunk_.a + Eigen::Vector3d(0.0, 0.0, 9.81));
  // Joint speeds by a central difference of the motion itself (rolling feet included).
  constexpr double kEps = 1e-6;
  SyntheticRobot ahead = *this, behind = *this;
  ahead.Advance(kEps);
  behind.trunk_.v = -trunk_.v;
  behind.trunk_.w = -trunk_.w;
  for (auto& v : behind.foot_v_) v = -v;
  behind.Advance(kEps);
  for (int leg = 0; leg < 4; ++leg) {
    const model::LegJointVector q = JointAngles(leg, trunk_.p, trunk_.q);
    const model::LegJointVector q_ahead = ahead.JointAngles(leg, ahead.trunk_.p, ahead.trunk_.q);
    const model::LegJointVector q_behind =
        behind.JointAngles(leg, behind.trunk_.p, behind.trunk_.q);
    s.q.segment<3>(3 * leg) = q;
    s.qd.segment<3>(3 * leg) = (q_ahead - q_behind) / (2 * kEps);
    s.foot_force_raw[leg] = contact_[leg] ? 5.0 * 40.0 : 0.0;  // 40 N at 5 counts/N
  }
  return s;
}

}  // namespace quadmpc::estimation::testing
