// The robot description: an immutable model of a Unitree-style quadruped built once from
// a URDF (Pinocchio's "Model"). Kinematics and mass properties are evaluated from it by
// the free functions in leg_kinematics.h and composite_inertia.h.
//
// What the loader does with a URDF:
// - Legs and joints are found BY NAME (leg_index.h): "<LEG>_{hip,thigh,calf}_joint" for
//   LEG in FR, FL, RR, RL, each REVOLUTE (or CONTINUOUS), and the foot as the link
//   "<LEG>_foot" or the child of the fixed joint "<LEG>_foot_fixed".
// - The body (trunk) frame B is the link named "trunk" if there is one, otherwise the
//   parent link of FR_hip_joint (e.g. "base").
// - Every joint other than the 12 leg joints (fixed joints, and any other joint type,
//   locked at q = 0) is rigid: the links it connects are lumped into one body. So the
//   robot has 13 bodies: the trunk (with e.g. a massless root "base", an IMU link) and
//   per leg hip, thigh and calf (the calf carrying its foot).
// - Visuals, meshes, materials, <gazebo> and <transmission> tags are ignored.
// Errors (missing file, malformed XML, a missing joint or foot, a leg joint of the wrong
// type or on the wrong body, bad limits, a massless trunk or leg body, joint axes/frames
// the analytic kinematics cannot handle, any error urdfdom reports while still returning
// a model, e.g. a number it cannot read in <inertia>) throw std::runtime_error at load
// time with a message naming what is wrong and the source, e.g.
// "joint 'RL_calf_joint' not found in models/x.urdf".
// Every <inertial>: mass finite and >= 0; inertia finite; mass > 0: inertia positive
// definite with principal moments obeying the triangle inequality; mass 0: inertia 0.
// The simulator (sim/plant) loads its URDF through this loader first, so both accept
// the same files and refuse the others with the same message.
//
// Frames: B trunk, H/T/C the hip, thigh and calf link frames (= their joint frames, per
// URDF). Units SI. Thread-safety: a loaded description is immutable and may be shared
// between threads. Loading allocates and is not thread-safe (it temporarily redirects
// urdfdom's console_bridge log to capture its error text); nothing else allocates.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "service/model/leg_index.h"

namespace quadmpc::model {

/// Joint-space vectors.
using LegJointVector = Eigen::Vector3d;                    ///< (hip, thigh, calf) of one leg
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;  ///< 12 joints, index 3*leg+role

/// Mass properties of one rigid body, expressed in its own frame L.
struct BodyInertia {
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();   ///< COM in L, m
  Eigen::Matrix3d I_Com_L = Eigen::Matrix3d::Zero();  ///< inertia about the COM, axes of L, kg m^2
};

/// Limits and dynamics of one joint, from the URDF's <limit> and <dynamics>.
struct JointLimits {
  double lower = 0.0;     ///< rad (-inf for a CONTINUOUS joint)
  double upper = 0.0;     ///< rad (+inf for a CONTINUOUS joint)
  double effort = 0.0;    ///< motor torque limit, N m (> 0)
  double velocity = 0.0;  ///< motor speed limit, rad/s (> 0)
  double damping = 0.0;   ///< viscous damping, N m s/rad (0 if not given)
  double friction = 0.0;  ///< Coulomb friction, N m (0 if not given)
};

/// One revolute joint of a leg chain, in the general form used by the reference chain
/// evaluation: X_PC(q) = [R_PJ, p_PJ] * Rot(axis_J, q), P the parent body's frame.
struct JointDescription {
  std::string name;        ///< URDF name, e.g. "FR_thigh_joint"
  std::string child_link;  ///< URDF child link (this body's frame)
  Eigen::Matrix3d R_PJ =
      Eigen::Matrix3d::Identity();                 ///< joint frame orientation in the parent body
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();  ///< joint frame origin in the parent body, m
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();  ///< unit rotation axis in the joint frame
  JointLimits limits;
};

/// One leg: the chain trunk -> hip -> thigh -> calf -> foot centre.
struct LegDescription {
  std::array<JointDescription, kJointsPerLeg> joints;  ///< hip, thigh, calf
  /// Lumped mass properties of the hip, thigh and calf bodies (the calf includes the
  /// foot), each in its own link frame.
  std::array<BodyInertia, kJointsPerLeg> bodies;
  std::string foot_link;                           ///< URDF foot link name
  Eigen::Vector3d p_CF = Eigen::Vector3d::Zero();  ///< foot (sphere) centre in the calf frame, m
  double foot_radius = 0.0;                        ///< foot sphere radius, m

  // The same chain in the form the analytic kinematics use (joint frames unrotated,
  // axes +-x, +-y, +-y; checked at load time). For the A1 (FR leg):
  // p_BH = (0.1805, -0.047, 0), p_HT = (0, -0.0838, 0), p_TC = (0, 0, -0.2), p_CF above.
  Eigen::Vector3d p_BH = Eigen::Vector3d::Zero();  ///< hip joint origin in B, m
  Eigen::Vector3d p_HT = Eigen::Vector3d::Zero();  ///< thigh joint origin in H, m
  Eigen::Vector3d p_TC = Eigen::Vector3d::Zero();  ///< calf joint origin in T, m
  /// +1 or -1: the joint axes are axis_sign(0)*x, axis_sign(1)*y, axis_sign(2)*y.
  Eigen::Vector3d axis_sign = Eigen::Vector3d::Ones();

  /// Signed sideways distance from the hip axis to the leg's sagittal plane, m:
  /// the y component of p_HT + p_TC + p_CF (A1: +0.0838 left legs, -0.0838 right legs).
  double hip_offset() const { return p_HT.y() + p_TC.y() + p_CF.y(); }
  /// Thigh length |p_TC| and calf length |p_CF|, m (A1: 0.2 and 0.2).
  double thigh_length() const { return p_TC.norm(); }
  double calf_length() const { return p_CF.norm(); }
};

/// The whole robot. Immutable; build it with FromUrdfFile / FromUrdfString.
class RobotDescription {
 public:
  /// Loads a URDF file. Throws std::runtime_error naming the file and what is missing.
  static RobotDescription FromUrdfFile(const std::string& path);
  /// Parses URDF text; `source_name` is used in error messages in place of a path.
  static RobotDescription FromUrdfString(const std::string& urdf_xml,
                                         const std::string& source_name = "<urdf string>");

  const std::string& robot_name() const { return robot_name_; }  ///< <robot name=...>
  const std::string& source() const { return source_; }          ///< path or source_name
  const std::string& trunk_link() const { return trunk_link_; }  ///< the link defining B

  /// Lumped trunk body (trunk link plus every link rigidly attached to it), in B.
  const BodyInertia& trunk_inertia() const { return trunk_; }
  /// Sum of all link masses, kg (A1: 13.74).
  double total_mass() const { return total_mass_; }

  /// leg in [0, 4): kFR, kFL, kRR, kRL.
  const LegDescription& leg(int leg) const { return legs_[leg]; }
  /// joint in [0, 12): JointIndex(leg, role).
  const JointDescription& joint(int joint) const {
    return legs_[LegOfJoint(joint)].joints[RoleOfJoint(joint)];
  }

  /// Per-joint limits in joint-index order.
  const JointVector& lower_limits() const { return lower_; }        ///< rad
  const JointVector& upper_limits() const { return upper_; }        ///< rad
  const JointVector& effort_limits() const { return effort_; }      ///< N m
  const JointVector& velocity_limits() const { return velocity_; }  ///< rad/s

  /// Names of non-leg joints that are not FIXED but were locked at q = 0 (usually empty).
  const std::vector<std::string>& locked_joints() const { return locked_joints_; }

 private:
  RobotDescription() = default;
  friend class UrdfLoader;

  std::string robot_name_;
  std::string source_;
  std::string trunk_link_;
  BodyInertia trunk_;
  double total_mass_ = 0.0;
  std::array<LegDescription, kNumLegs> legs_;
  JointVector lower_ = JointVector::Zero();
  JointVector upper_ = JointVector::Zero();
  JointVector effort_ = JointVector::Zero();
  JointVector velocity_ = JointVector::Zero();
  std::vector<std::string> locked_joints_;
};

}  // namespace quadmpc::model
