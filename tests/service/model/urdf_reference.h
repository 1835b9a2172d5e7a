// Test-only reference computed straight from urdfdom, independent of the loader's
// lumping and of the analytic kinematics: every link's pose by walking the URDF tree from
// the link up to the root (X_PC = origin * Rot(axis, q) per joint), and whole-robot mass
// properties by summing every link's <inertial> with the parallel-axis theorem by hand.
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include "service/model/robot_description.h"

namespace quadmpc::model::testing {

/// Absolute path of a file in the repository (tests must not depend on ../shared).
inline std::string SourcePath(const std::string& relative) {
  return std::string(QUADMPC_SOURCE_DIR) + "/" + relative;
}

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

class UrdfReference {
 public:
  /// Parses `path` with urdfdom (aborts the test on failure); `body_link` is the link
  /// whose frame is the body frame B.
  UrdfReference(const std::string& path, const std::string& body_link);

  /// Pose of link `link` in B at the 12 leg joint angles q (other joints at 0).
  Pose LinkPoseInBody(const std::string& link, const JointVector& q) const;
  /// Centre of the first collision sphere of link `foot_link`, in B.
  Eigen::Vector3d SphereCentreInBody(const std::string& foot_link, const JointVector& q) const;

  double TotalMass() const;
  /// Whole-robot COM in B and inertia about it, axes of B.
  void CompositeInertia(const JointVector& q, Eigen::Vector3d* com_B,
                        Eigen::Matrix3d* I_com_B) const;

 private:
  Pose RootPose(const std::string& link, const JointVector& q) const;

  urdf::ModelInterfaceSharedPtr model_;
  std::string body_link_;
  std::map<std::string, int> joint_index_;
};

}  // namespace quadmpc::model::testing
