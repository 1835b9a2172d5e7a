#include "tests/service/model/urdf_reference.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

namespace quadmpc::model::testing {
namespace {

Pose FromUrdf(const urdf::Pose& pose) {
  double roll, pitch, yaw;
  pose.rotation.getRPY(roll, pitch, yaw);
  // URDF rpy: fixed axes X, Y, Z => R = Rz(yaw) Ry(pitch) Rx(roll). (Deliberately not the
  // quaternion path the loader uses.)
  Pose out;
  out.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
  out.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return out;
}

Pose Compose(const Pose& a, const Pose& b) { return {a.R * b.R, a.p + a.R * b.p}; }

}  // namespace

UrdfReference::UrdfReference(const std::string& path, const std::string& body_link)
    : model_(urdf::parseURDFFile(path)), body_link_(body_link) {
  if (!model_) ADD_FAILURE() << "urdfdom could not parse " << path;
  for (int j = 0; j < kNumJoints; ++j) joint_index_[kJointNames[j]] = j;
}

Pose UrdfReference::RootPose(const std::string& link_name, const JointVector& q) const {
  urdf::LinkConstSharedPtr link = model_->getLink(link_name);
  Pose X;  // accumulates X_root_link from the link upward
  while (link && link->parent_joint) {
    const urdf::Joint& joint = *link->parent_joint;
    Pose X_PC = FromUrdf(joint.parent_to_joint_origin_transform);
    auto it = joint_index_.find(joint.name);
    if (it != joint_index_.end()) {
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      X_PC.R = X_PC.R * Eigen::AngleAxisd(q(it->second), axis.normalized()).toRotationMatrix();
    }
    X = Compose(X_PC, X);
    link = model_->getLink(joint.parent_link_name);
  }
  return X;
}

Pose UrdfReference::LinkPoseInBody(const std::string& link, const JointVector& q) const {
  const Pose X_root_body = RootPose(body_link_, q);
  const Pose X_root_link = RootPose(link, q);
  return {X_root_body.R.transpose() * X_root_link.R,
          X_root_body.R.transpose() * (X_root_link.p - X_root_body.p)};
}

Eigen::Vector3d UrdfReference::SphereCentreInBody(const std::string& foot_link,
                                                  const JointVector& q) const {
  urdf::LinkConstSharedPtr link = model_->getLink(foot_link);
  const Pose X_BL = LinkPoseInBody(foot_link, q);
  for (const auto& c : link->collision_array) {
    if (c->geometry->type == urdf::Geometry::SPHERE) {
      return Compose(X_BL, FromUrdf(c->origin)).p;
    }
  }
  ADD_FAILURE() << "no sphere on " << foot_link;
  return Eigen::Vector3d::Zero();
}

double UrdfReference::TotalMass() const {
  double m = 0.0;
  for (const auto& [name, link] : model_->links_) {
    if (link->inertial) m += link->inertial->mass;
  }
  return m;
}

void UrdfReference::CompositeInertia(const JointVector& q, Eigen::Vector3d* com_B,
                                     Eigen::Matrix3d* I_com_B) const {
  // First pass: COM. Second pass: about the COM, per link: R I R^T + m (|d|^2 1 - d d^T).
  double m_total = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (const auto& [name, link] : model_->links_) {
    if (!link->inertial) continue;
    const Pose X = Compose(LinkPoseInBody(name, q), FromUrdf(link->inertial->origin));
    m_total += link->inertial->mass;
    first += link->inertial->mass * X.p;
  }
  *com_B = first / m_total;
  I_com_B->setZero();
  for (const auto& [name, link] : model_->links_) {
    if (!link->inertial) continue;
    const auto& in = *link->inertial;
    const Pose X = Compose(LinkPoseInBody(name, q), FromUrdf(in.origin));
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d d = X.p - *com_B;
    Eigen::Matrix3d shift;  // parallel axis, element by element
    shift << d.y() * d.y() + d.z() * d.z(), -d.x() * d.y(), -d.x() * d.z(),  //
        -d.x() * d.y(), d.x() * d.x() + d.z() * d.z(), -d.y() * d.z(),       //
        -d.x() * d.z(), -d.y() * d.z(), d.x() * d.x() + d.y() * d.y();
    *I_com_B += X.R * I * X.R.transpose() + in.mass * shift;
  }
}

}  // namespace quadmpc::model::testing
