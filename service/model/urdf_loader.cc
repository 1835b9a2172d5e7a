// URDF -> RobotDescription (see robot_description.h for the rules). urdfdom is used only
// here; nothing urdfdom-specific leaks into the public headers.
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "service/model/robot_description.h"

namespace quadmpc::model {
namespace {

// A rigid transform X_AB: orientation and origin of frame B in frame A.
struct Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

Transform operator*(const Transform& a, const Transform& b) { return {a.R * b.R, a.p + a.R * b.p}; }

Transform Inverse(const Transform& a) { return {a.R.transpose(), -(a.R.transpose() * a.p)}; }

Transform FromUrdf(const urdf::Pose& pose) {
  Transform x;
  // urdf::Rotation stores x, y, z, w; Eigen's constructor takes (w, x, y, z).
  x.R = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
            .normalized()
            .toRotationMatrix();
  x.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return x;
}

std::string Num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

const char* JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// Collects urdfdom's console_bridge messages while alive, so a parse failure can say why.
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() { console_bridge::useOutputHandler(this); }
  ~LogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    }
  }
  /// Warnings and errors.
  const std::string& text() const { return text_; }
  /// Errors only: urdfdom reports some (a bad number in <inertia>) and still returns a
  /// model, with the element dropped.
  const std::string& errors() const { return errors_; }

 private:
  std::string text_;
  std::string errors_;
};

// The inertia rules for one link's <inertial> (mass m, inertia I about its centre of
// mass): m finite and >= 0; I finite and symmetric by construction; m > 0: I positive
// definite with principal moments obeying the triangle inequality (a physical body:
// each moment at most the sum of the other two); m = 0: I = 0. Returns "" or why not.
std::string CheckInertial(double mass, const Eigen::Matrix3d& I) {
  if (!std::isfinite(mass) || mass < 0.0)
    return "has mass " + Num(mass) + " (must be finite and >= 0)";
  std::ostringstream tensor;
  tensor << "(ixx " << I(0, 0) << ", iyy " << I(1, 1) << ", izz " << I(2, 2) << ", ixy " << I(0, 1)
         << ", ixz " << I(0, 2) << ", iyz " << I(1, 2) << ")";
  if (!I.allFinite()) return "has a non-finite inertia " + tensor.str();
  if (mass == 0.0) {
    if (!I.isZero(0.0))
      return "has mass 0 but inertia " + tensor.str() + " (a massless link has none)";
    return "";
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  std::ostringstream principal;
  principal << "principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2];
  if (!(moments[0] > 0.0)) {
    return "has inertia " + tensor.str() + " that is not positive definite (" + principal.str() +
           "; each must be > 0)";
  }
  // Sorted ascending: only the largest can exceed the sum of the other two. The slack
  // covers the eigenvalue rounding only.
  const double slack = 8.0 * std::numeric_limits<double>::epsilon() * moments.sum();
  if (moments[2] > moments[0] + moments[1] + slack) {
    return "has inertia " + tensor.str() + " that violates the triangle inequality (" +
           principal.str() + ": " + Num(moments[2]) + " > " + Num(moments[0]) + " + " +
           Num(moments[1]) + "; no rigid body has that)";
  }
  return "";
}

// A link of a body cluster and its pose in the cluster's frame.
struct ClusterLink {
  urdf::LinkConstSharedPtr link;
  Transform X_BL;  // pose of the link in the body frame
};

}  // namespace

// Builds a RobotDescription; friend of RobotDescription.
class UrdfLoader {
 public:
  UrdfLoader(const urdf::ModelInterface& model, std::string source)
      : model_(model), source_(std::move(source)) {}

  RobotDescription Load();

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(what + " in " + source_);
  }

  bool IsLegJoint(const std::string& name) const { return leg_joint_names_.count(name) > 0; }

  // All links connected to `root` through joints that are not leg joints, with their
  // poses in root's frame. Marks them with `cluster_id`.
  std::vector<ClusterLink> Cluster(const urdf::LinkConstSharedPtr& root, int cluster_id);
  BodyInertia Lump(const std::vector<ClusterLink>& cluster) const;
  const ClusterLink* FindIn(const std::vector<ClusterLink>& cluster,
                            const std::string& link_name) const;
  JointLimits ReadLimits(const urdf::Joint& joint) const;

  // Load()'s steps.
  using LegJoints = std::array<urdf::JointConstSharedPtr, kNumJoints>;
  using LegClusters = std::array<std::vector<ClusterLink>, kJointsPerLeg>;
  /// The 12 leg joints by name, each revolute or continuous.
  LegJoints FindLegJoints();
  /// The link named trunk, else the parent of the first hip joint.
  urdf::LinkConstSharedPtr FindTrunk(const LegJoints& joints) const;
  /// Leg `leg`'s hip, thigh and calf bodies down the chain from the trunk; their mass.
  double LoadLegChain(int leg, const LegJoints& joints,
                      const std::vector<ClusterLink>& trunk_cluster, const std::string& trunk_name,
                      LegDescription* out, LegClusters* clusters);
  /// One leg joint's frame, axis and limits, checked against the analytic kinematics.
  void LoadJoint(const urdf::Joint& joint, const ClusterLink& parent_link, int role,
                 JointDescription* jd, double* axis_sign) const;
  /// The foot link fixed to the calf, its collision sphere and the link lengths.
  void LoadFoot(int leg, const std::vector<ClusterLink>& calf_cluster, LegDescription* out) const;
  /// Every link belongs to the trunk or a leg body.
  void CheckEveryLinkConnected(const std::string& trunk_name) const;

  const urdf::ModelInterface& model_;
  std::string source_;
  std::set<std::string> leg_joint_names_;
  std::map<std::string, int> cluster_of_link_;
  std::vector<std::string> locked_joints_;
};

std::vector<ClusterLink> UrdfLoader::Cluster(const urdf::LinkConstSharedPtr& root, int cluster_id) {
  std::vector<ClusterLink> out;
  std::vector<ClusterLink> stack{{root, Transform{}}};
  std::set<std::string> seen{root->name};
  while (!stack.empty()) {
    ClusterLink current = stack.back();
    stack.pop_back();
    cluster_of_link_[current.link->name] = cluster_id;
    out.push_back(current);
    // Down through rigid child joints.
    for (const auto& joint : current.link->child_joints) {
      if (IsLegJoint(joint->name)) continue;
      if (seen.count(joint->child_link_name)) continue;
      urdf::LinkConstSharedPtr child = model_.getLink(joint->child_link_name);
      if (!child)
        Fail("link '" + joint->child_link_name + "' of joint '" + joint->name + "' not found");
      if (joint->type != urdf::Joint::FIXED) locked_joints_.push_back(joint->name);
      seen.insert(child->name);
      stack.push_back({child, current.X_BL * FromUrdf(joint->parent_to_joint_origin_transform)});
    }
    // Up through a rigid parent joint.
    const auto& joint = current.link->parent_joint;
    if (joint && !IsLegJoint(joint->name) && !seen.count(joint->parent_link_name)) {
      urdf::LinkConstSharedPtr parent = model_.getLink(joint->parent_link_name);
      if (!parent)
        Fail("link '" + joint->parent_link_name + "' of joint '" + joint->name + "' not found");
      if (joint->type != urdf::Joint::FIXED) locked_joints_.push_back(joint->name);
      seen.insert(parent->name);
      stack.push_back(
          {parent, current.X_BL * Inverse(FromUrdf(joint->parent_to_joint_origin_transform))});
    }
  }
  return out;
}

BodyInertia UrdfLoader::Lump(const std::vector<ClusterLink>& cluster) const {
  BodyInertia body;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  struct Part {
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;
  };
  std::vector<Part> parts;
  for (const ClusterLink& cl : cluster) {
    const auto& in = cl.link->inertial;
    if (!in) continue;
    Eigen::Matrix3d I_I;
    I_I << in->ixx, in->ixy, in->ixz,  //
        in->ixy, in->iyy, in->iyz,     //
        in->ixz, in->iyz, in->izz;
    if (const std::string why = CheckInertial(in->mass, I_I); !why.empty()) {
      Fail("link '" + cl.link->name + "' " + why);
    }
    const Transform X_BI = cl.X_BL * FromUrdf(in->origin);
    parts.push_back({in->mass, X_BI.p, X_BI.R * I_I * X_BI.R.transpose()});
    body.mass += in->mass;
    first_moment += in->mass * X_BI.p;
  }
  if (body.mass > 0.0) body.p_LCom = first_moment / body.mass;
  for (const Part& part : parts) {
    const Eigen::Vector3d d = part.c - body.p_LCom;
    body.I_Com_L +=
        part.I + part.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return body;
}

const ClusterLink* UrdfLoader::FindIn(const std::vector<ClusterLink>& cluster,
                                      const std::string& link_name) const {
  for (const ClusterLink& cl : cluster) {
    if (cl.link->name == link_name) return &cl;
  }
  return nullptr;
}

JointLimits UrdfLoader::ReadLimits(const urdf::Joint& joint) const {
  JointLimits limits;
  const std::string where = "joint '" + joint.name + "'";
  if (!joint.limits) Fail(where + " has no <limit> (effort and velocity are required)");
  if (joint.type == urdf::Joint::CONTINUOUS) {
    limits.lower = -std::numeric_limits<double>::infinity();
    limits.upper = std::numeric_limits<double>::infinity();
  } else {
    limits.lower = joint.limits->lower;
    limits.upper = joint.limits->upper;
    if (!std::isfinite(limits.lower) || !std::isfinite(limits.upper) ||
        !(limits.lower < limits.upper)) {
      Fail(where + " has limit lower " + Num(limits.lower) + " >= upper " + Num(limits.upper) +
           " (need lower < upper)");
    }
  }
  limits.effort = joint.limits->effort;
  limits.velocity = joint.limits->velocity;
  if (!std::isfinite(limits.effort) || !(limits.effort > 0.0)) {
    Fail(where + " has limit effort " + Num(limits.effort) + " (must be > 0)");
  }
  if (!std::isfinite(limits.velocity) || !(limits.velocity > 0.0)) {
    Fail(where + " has limit velocity " + Num(limits.velocity) + " (must be > 0)");
  }
  if (joint.dynamics) {
    limits.damping = joint.dynamics->damping;
    limits.friction = joint.dynamics->friction;
  }
  return limits;
}

RobotDescription UrdfLoader::Load() {
  RobotDescription desc;
  desc.robot_name_ = model_.getName();
  desc.source_ = source_;
  const LegJoints joints = FindLegJoints();
  const urdf::LinkConstSharedPtr trunk = FindTrunk(joints);
  desc.trunk_link_ = trunk->name;
  const std::vector<ClusterLink> trunk_cluster = Cluster(trunk, 0);
  desc.trunk_ = Lump(trunk_cluster);
  if (!(desc.trunk_.mass > 0.0)) {
    Fail("trunk body '" + trunk->name + "' has no mass (no <inertial> on it or its fixed links)");
  }
  double total_mass = desc.trunk_.mass;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegDescription& out = desc.legs_[leg];
    LegClusters clusters;
    total_mass += LoadLegChain(leg, joints, trunk_cluster, trunk->name, &out, &clusters);
    out.p_BH = out.joints[kHip].p_PJ;
    out.p_HT = out.joints[kThigh].p_PJ;
    out.p_TC = out.joints[kCalf].p_PJ;
    LoadFoot(leg, clusters[kCalf], &out);
    for (int role = 0; role < kJointsPerLeg; ++role) {
      const int j = JointIndex(leg, role);
      desc.lower_(j) = out.joints[role].limits.lower;
      desc.upper_(j) = out.joints[role].limits.upper;
      desc.effort_(j) = out.joints[role].limits.effort;
      desc.velocity_(j) = out.joints[role].limits.velocity;
    }
  }
  CheckEveryLinkConnected(trunk->name);
  desc.total_mass_ = total_mass;
  desc.locked_joints_ = locked_joints_;
  return desc;
}

UrdfLoader::LegJoints UrdfLoader::FindLegJoints() {
  LegJoints joints;
  for (int j = 0; j < kNumJoints; ++j) leg_joint_names_.insert(kJointNames[j]);
  for (int j = 0; j < kNumJoints; ++j) {
    joints[j] = model_.getJoint(kJointNames[j]);
    if (!joints[j]) Fail(std::string("joint '") + kJointNames[j] + "' not found");
    if (joints[j]->type != urdf::Joint::REVOLUTE && joints[j]->type != urdf::Joint::CONTINUOUS) {
      Fail(std::string("joint '") + kJointNames[j] + "' must be revolute or continuous, is " +
           JointTypeName(joints[j]->type));
    }
  }

  return joints;
}

urdf::LinkConstSharedPtr UrdfLoader::FindTrunk(const LegJoints& joints) const {
  urdf::LinkConstSharedPtr trunk = model_.getLink("trunk");
  if (!trunk) trunk = model_.getLink(joints[JointIndex(kFR, kHip)]->parent_link_name);
  if (!trunk) Fail("trunk link (neither 'trunk' nor the parent of 'FR_hip_joint') not found");
  return trunk;
}

double UrdfLoader::LoadLegChain(int leg, const LegJoints& joints,
                                const std::vector<ClusterLink>& trunk_cluster,
                                const std::string& trunk_name, LegDescription* out,
                                LegClusters* clusters) {
  const std::vector<ClusterLink>* parent_cluster = &trunk_cluster;
  int parent_id = 0;
  std::string parent_body = trunk_name;
  double mass = 0.0;
  for (int role = 0; role < kJointsPerLeg; ++role) {
    const int index = JointIndex(leg, role);
    const urdf::Joint& joint = *joints[index];
    // The joint must hang off the previous body of the chain.
    auto it = cluster_of_link_.find(joint.parent_link_name);
    if (it == cluster_of_link_.end() || it->second != parent_id) {
      Fail("joint '" + joint.name + "' must be attached to body '" + parent_body +
           "' (or a link fixed to it), but its parent is '" + joint.parent_link_name + "'");
    }
    const ClusterLink* parent_link = FindIn(*parent_cluster, joint.parent_link_name);
    urdf::LinkConstSharedPtr child = model_.getLink(joint.child_link_name);
    if (!child)
      Fail("link '" + joint.child_link_name + "' of joint '" + joint.name + "' not found");
    const int id = 1 + index;
    (*clusters)[role] = Cluster(child, id);
    LoadJoint(joint, *parent_link, role, &out->joints[role], &out->axis_sign(role));
    out->joints[role].child_link = child->name;
    out->bodies[role] = Lump((*clusters)[role]);
    if (!(out->bodies[role].mass > 0.0)) {
      // A massless moving body makes the articulated inertia singular (the simulator
      // cannot integrate it).
      Fail("leg body '" + child->name + "' of joint '" + joint.name +
           "' has no mass (no <inertial> with mass > 0 on it or its fixed links)");
    }
    mass += out->bodies[role].mass;
    parent_cluster = &(*clusters)[role];
    parent_id = id;
    parent_body = child->name;
  }
  return mass;
}

void UrdfLoader::LoadJoint(const urdf::Joint& joint, const ClusterLink& parent_link, int role,
                           JointDescription* jd, double* axis_sign) const {
  jd->name = joint.name;
  const Transform X_PJ = parent_link.X_BL * FromUrdf(joint.parent_to_joint_origin_transform);
  jd->R_PJ = X_PJ.R;
  jd->p_PJ = X_PJ.p;
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!axis.allFinite() || axis.norm() < 1e-9) {
    Fail("joint '" + joint.name + "' has axis " + Vec(axis) + " (must be non-zero)");
  }
  jd->axis_J = axis.normalized();
  jd->limits = ReadLimits(joint);
  // Analytic form: unrotated joint frames, axes +-x (hip) and +-y (thigh, calf).
  const Eigen::Vector3d expected =
      role == kHip ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const double dot = jd->axis_J.dot(expected);
  if (!jd->R_PJ.isIdentity(1e-9) || std::abs(std::abs(dot) - 1.0) > 1e-9) {
    Fail("joint '" + joint.name + "': the analytic leg kinematics need axis " +
         (role == kHip ? "+-x" : "+-y") +
         " and a joint frame unrotated relative to its parent body, got axis " + Vec(jd->axis_J) +
         (jd->R_PJ.isIdentity(1e-9) ? "" : " and a rotated frame"));
  }
  *axis_sign = dot > 0.0 ? 1.0 : -1.0;
}

void UrdfLoader::LoadFoot(int leg, const std::vector<ClusterLink>& calf_cluster,
                          LegDescription* leg_out) const {
  LegDescription& out = *leg_out;
  // The foot: a link "<LEG>_foot" or the child of the fixed joint "<LEG>_foot_fixed".
  std::string foot_name = kFootLinkNames[leg];
  if (!model_.getLink(foot_name)) {
    urdf::JointConstSharedPtr foot_joint = model_.getJoint(kFootJointNames[leg]);
    if (!foot_joint) {
      Fail(std::string("foot of leg ") + kLegNames[leg] + " not found: no link '" +
           kFootLinkNames[leg] + "' and no joint '" + kFootJointNames[leg] + "'");
    }
    foot_name = foot_joint->child_link_name;
  }
  const ClusterLink* foot = FindIn(calf_cluster, foot_name);
  if (!foot) {
    Fail("foot link '" + foot_name + "' must be fixed to the calf '" +
         out.joints[kCalf].child_link + "'");
  }
  out.foot_link = foot_name;
  bool have_sphere = false;
  for (const auto& collision : foot->link->collision_array) {
    if (collision && collision->geometry && collision->geometry->type == urdf::Geometry::SPHERE) {
      const auto sphere = std::static_pointer_cast<const urdf::Sphere>(collision->geometry);
      out.foot_radius = sphere->radius;
      out.p_CF = (foot->X_BL * FromUrdf(collision->origin)).p;
      have_sphere = true;
      break;
    }
  }
  if (!have_sphere) {
    Fail("foot link '" + foot_name + "' has no <collision> sphere (needed for the foot radius)");
  }
  if (!(out.foot_radius >= 0.0) || !std::isfinite(out.foot_radius)) {
    Fail("foot link '" + foot_name + "' has sphere radius " + Num(out.foot_radius));
  }
  // The inverse kinematics needs both sagittal links to have length.
  if (std::hypot(out.p_TC.x(), out.p_TC.z()) < 1e-6) {
    Fail("joint '" + out.joints[kCalf].name + "' has no offset from the thigh joint in x-z " +
         Vec(out.p_TC));
  }
  if (std::hypot(out.p_CF.x(), out.p_CF.z()) < 1e-6) {
    Fail("foot '" + foot_name + "' has no offset from the calf joint in x-z " + Vec(out.p_CF));
  }
}

void UrdfLoader::CheckEveryLinkConnected(const std::string& trunk_name) const {
  // Every link must belong to the trunk or a leg body (a tree rooted elsewhere, e.g. a
  // trunk hanging below a leg, would leave some out).
  for (const auto& [name, link] : model_.links_) {
    if (!cluster_of_link_.count(name)) {
      Fail("link '" + name + "' is not connected to the trunk '" + trunk_name +
           "' or a leg (is the trunk the root of the tree?)");
    }
  }
}

namespace {

RobotDescription Parse(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  std::string log;
  std::string errors;
  {
    LogCapture capture;
    model = urdf::parseURDF(xml);
    log = capture.text();
    errors = capture.errors();
  }
  if (!model) {
    throw std::runtime_error("failed to parse URDF " + source +
                             (log.empty() ? std::string() : ": " + log));
  }
  if (!errors.empty()) throw std::runtime_error("failed to parse URDF " + source + ": " + errors);
  return UrdfLoader(*model, source).Load();
}

}  // namespace

RobotDescription RobotDescription::FromUrdfFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot open URDF file '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  return Parse(text.str(), path);
}

RobotDescription RobotDescription::FromUrdfString(const std::string& urdf_xml,
                                                  const std::string& source_name) {
  return Parse(urdf_xml, source_name);
}

}  // namespace quadmpc::model
