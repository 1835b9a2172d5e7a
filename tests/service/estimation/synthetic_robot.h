// A synthetic A1 for the estimator's tests: the trunk moves along a known trajectory, the
// feet stand where the test puts them (or slide) and, being spheres, roll on the ground
// as their calves turn (the centre moves by ω_calf × r, the calf's turn found from the
// URDF chain at the two poses), and Sense() gives what perfect sensors would read — joint angles and speeds from inverse kinematics, the IMU's specific force,
// rates and orientation, and the foot forces (a fixed load on feet in contact).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "service/estimation/sensor_sample.h"
#include "service/model/robot_description.h"

namespace quadmpc::estimation::testing {

const model::RobotDescription& A1();

struct TrunkState {
  Eigen::Vector3d p = Eigen::Vector3d(0.0, 0.0, 0.28);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< world
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< world, gravity not included
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< world
};

class SyntheticRobot {
 public:
  /// Feet under the hips, on the ground, the trunk at `trunk`.
  explicit SyntheticRobot(const TrunkState& trunk);

  TrunkState& trunk() { return trunk_; }
  /// Foot centre, world; and its velocity (0 unless it slides).
  Eigen::Vector3d& foot(int leg) { return foot_[leg]; }
  Eigen::Vector3d& foot_velocity(int leg) { return foot_v_[leg]; }
  std::array<bool, 4>& contact() { return contact_; }
  /// Advances the trunk (constant a and ω) and sliding feet by dt.
  void Advance(double dt);
  /// Perfect sensor readings at `time`, sample number `seq`.
  SensorSample Sense(std::uint64_t seq, double time) const;

 private:
  /// Joint angles of `leg` with the trunk at (p, q).
  model::LegJointVector JointAngles(int leg, const Eigen::Vector3d& p,
                                    const Eigen::Quaterniond& q) const;
  /// The calf's orientation in world.
  Eigen::Matrix3d CalfRotation(int leg, const Eigen::Vector3d& p,
                               const Eigen::Quaterniond& q) const;

  TrunkState trunk_;
  std::array<Eigen::Vector3d, 4> foot_{};
  std::array<Eigen::Vector3d, 4> foot_v_{};
  std::array<bool, 4> contact_{true, true, true, true};
};

}  // namespace quadmpc::estimation::testing
