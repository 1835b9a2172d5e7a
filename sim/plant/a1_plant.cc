#include "sim/plant/a1_plant.h"

#include <urdf_parser/urdf_parser.h>

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "service/model/robot_description.h"

namespace quadmpc::sim {
namespace {

using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::Rotation;
using SimTK::Stage;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;

Transform ToTransform(const urdf::Pose& pose) {
  const SimTK::Quaternion quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return Transform(Rotation(quat), Vec3(pose.position.x, pose.position.y, pose.position.z));
}

std::string LegLinkName(int leg, const char* part) {
  return std::string(model::kLegNames[leg]) + "_" + part;
}

// A link's place in the Simbody tree: the mobilized body it was lumped into and its
// frame in that body's frame.
// The mass properties of a group of links rigidly attached to one body (each with its frame
// in the body), about the body origin, in the body frame. Throws when the group has no mass.
SimTK::MassProperties LumpedMassProperties(
    const std::string& name,
    const std::vector<std::pair<urdf::LinkConstSharedPtr, Transform>>& group) {
  double mass = 0.0;
  Vec3 first_moment(0);
  SimTK::Inertia inertia_Bo(0);
  for (const auto& [link, X_BL] : group) {
    if (!link->inertial || link->inertial->mass <= 0.0) continue;
    const urdf::Inertial& in = *link->inertial;
    const Transform X_BI = X_BL * ToTransform(in.origin);
    const SimTK::Inertia Ic_I(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
    inertia_Bo += Ic_I.reexpress(~X_BI.R()).shiftFromMassCenter(-X_BI.p(), in.mass);
    mass += in.mass;
    first_moment += in.mass * X_BI.p();
  }
  if (mass <= 0.0) {
    throw std::runtime_error("URDF link '" + name +
                             "' and its fixed children have no mass; a massless moving body "
                             "makes the articulated inertia singular");
  }
  return SimTK::MassProperties(mass, first_moment / mass, inertia_Bo);
}

struct LinkFrame {
  MobilizedBodyIndex body;
  Transform X_BL;
};

// A sphere used for contact, on a mobilized body.
struct CollisionSphere {
  MobilizedBodyIndex body;
  Vec3 p_BS;
  double radius;
  int foot;  // leg index for feet, -1 for body spheres
};

// Adds the axis-aligned bounds (in frame B) of one URDF collision geometry placed at X_BC.
void ExtendBounds(const urdf::Geometry& geometry, const Transform& X_BC, Vec3& lo, Vec3& hi) {
  Vec3 half(0);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      half = Vec3(box.dim.x / 2, box.dim.y / 2, box.dim.z / 2);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(geometry);
      half = Vec3(cyl.radius, cyl.radius, cyl.length / 2);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      half = Vec3(sphere.radius);
      break;
    }
    default:
      return;  // meshes carry no usable size here
  }
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p_C((corner & 1 ? 1 : -1) * half[0], (corner & 2 ? 1 : -1) * half[1],
                   (corner & 4 ? 1 : -1) * half[2]);
    const Vec3 p_B = X_BC * p_C;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p_B[k]);
      hi[k] = std::max(hi[k], p_B[k]);
    }
  }
}

}  // namespace

class A1Plant::Impl {
 public:
  explicit Impl(const PlantSettings& settings);

  void Build(const urdf::ModelInterface& model);
  /// Build's parts, in order: the mobilized bodies, the joints in plant order, the contact
  /// spheres and surfaces, the visualizer's decorations, then the topology realized.
  void BuildBodies(const urdf::ModelInterface& model);
  void MapJoints();
  void BuildContacts(const urdf::ModelInterface& model);
  void AddDecorations();
  void StartVisualizer();
  void Realize();
  /// The body and frame of URDF link `name`; throws when there is none.
  const LinkFrame& FindLink(const std::string& name) const;
  void Reset(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& quat_WB, const JointVector& q);
  double LowestPointBelowTrunk(const JointVector& q, bool feet_only) const;
  CommandStatus SetCommand(const MotorCommand& command);
  void Advance(int num_steps);
  void StepOnce();
  void UpdateSample();
  /// The platform's force on foot `leg` at state s (world frame, at the contact point
  /// *p_W_contact); zero when the foot does not touch the platform.
  Vec3 PlatformForce(const State& s, int leg, Vec3* p_W_contact) const;

  PlantSettings settings_;
  PlantInfo info_;
  PlantSample sample_;
  PlantCounters counters_;

  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::ContactTrackerSubsystem tracker_;
  SimTK::CompliantContactSubsystem contact_;
  std::unique_ptr<SimTK::Force::DiscreteForces> discrete_forces_;
  std::unique_ptr<SimTK::SemiExplicitEulerIntegrator> integrator_;
  std::unique_ptr<SimTK::Visualizer> visualizer_;
  State model_state_;            // realized to Model, zero velocity, default pose
  mutable State scratch_state_;  // for kinematic queries

  std::map<std::string, LinkFrame> link_frames_;
  std::map<std::string, MobilizedBody> joints_by_name_;
  std::map<std::string, urdf::JointConstSharedPtr> urdf_joints_;
  std::vector<CollisionSphere> spheres_;
  std::vector<int> surface_foot_;  // per ContactSurfaceIndex: leg, -1 body, -2 ground
  int ground_ordinal_ = -1;        // the ground's contact surface on the Ground body
  std::vector<std::pair<MobilizedBodyIndex, int>> sphere_ordinals_;  // per sphere: body, surface

  MobilizedBody trunk_body_;
  Transform X_BT_;  // trunk link in its mobilized body
  Transform X_BI_;  // imu link in the trunk's mobilized body
  std::array<MobilizedBody, kNumJoints> joint_bodies_;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> u_index_{};
  std::array<MobilizedBodyIndex, kNumLegs> foot_body_;
  std::array<Vec3, kNumLegs> p_BF_;  // foot centres in their bodies
  std::array<MobilizedBodyIndex, kNumLegs> calf_body_;
  std::array<Vec3, kNumLegs> p_BK_;  // calf link origins (knees) in their bodies

  SimTK::Vector mobility_forces_;
  MotorCommand command_;
  bool have_command_ = false;
  std::uint64_t command_step_ = 0;
  std::uint64_t watchdog_steps_ = 0;
  MotorMode mode_ = MotorMode::kDamping;
  std::uint64_t step_count_ = 0;
  JointVector applied_tau_ = JointVector::Zero();
  Vec3 v_WI_before_advance_ = Vec3(0);  // IMU station velocity at the start of the last Advance()
  int steps_in_advance_ = 0;            // physics steps the last Advance() took
  Vec3 push_force_applied_ = Vec3(0);
};

A1Plant::Impl::Impl(const PlantSettings& settings)
    : settings_(settings),
      matter_(system_),
      forces_(system_),
      tracker_(system_),
      contact_(system_, tracker_) {
  const std::vector<std::string> errors = settings_.Validate();
  if (!errors.empty()) {
    std::string message = "invalid PlantSettings:";
    for (const std::string& e : errors) message += "\n  " + e;
    throw std::invalid_argument(message);
  }
  if (!std::ifstream(settings_.urdf_path).good()) {
    throw std::runtime_error("urdf_path '" + settings_.urdf_path + "' cannot be opened");
  }
  // The shared loader first: it checks what the controller relies on and every link's
  // mass and inertia (service/model/robot_description.h), so the service and the sim
  // accept the same files and refuse the others with the same message.
  model::RobotDescription::FromUrdfFile(settings_.urdf_path);  // throws; result not needed
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(settings_.urdf_path);
  if (!model) {
    throw std::runtime_error("urdf_path '" + settings_.urdf_path + "' is not a valid URDF");
  }
  Build(*model);
}

void A1Plant::Impl::Build(const urdf::ModelInterface& model) {
  system_.setUpDirection(SimTK::ZAxis);
  SimTK::Force::Gravity(forces_, matter_, -SimTK::ZAxis, settings_.gravity);
  BuildBodies(model);
  MapJoints();
  BuildContacts(model);
  if (settings_.visualize) AddDecorations();
  discrete_forces_ = std::make_unique<SimTK::Force::DiscreteForces>(forces_, matter_);

  if (settings_.visualize) StartVisualizer();
  Realize();
}

const LinkFrame& A1Plant::Impl::FindLink(const std::string& name) const {
  const auto it = link_frames_.find(name);
  if (it == link_frames_.end()) throw std::runtime_error("URDF has no link '" + name + "'");
  return it->second;
}

void A1Plant::Impl::BuildBodies(const urdf::ModelInterface& model) {
  // Lump fixed-joint groups; a Free root, a Pin per revolute joint.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    MobilizedBodyIndex parent;  // invalid for the root
    Transform X_PJ;             // joint frame in the parent body
    urdf::JointConstSharedPtr joint;
  };
  std::vector<Pending> pending;
  pending.push_back({model.getRoot(), MobilizedBodyIndex(), Transform(), nullptr});
  while (!pending.empty()) {
    const Pending item = pending.back();
    pending.pop_back();
    // Collect the link and its fixed descendants, with their frames in this body.
    std::vector<std::pair<urdf::LinkConstSharedPtr, Transform>> group;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Transform>> stack = {{item.link, Transform()}};
    while (!stack.empty()) {
      auto [link, X_BL] = stack.back();
      stack.pop_back();
      group.emplace_back(link, X_BL);
      for (const urdf::JointSharedPtr& joint : link->child_joints) {
        if (joint->type != urdf::Joint::FIXED) continue;
        stack.emplace_back(model.getLink(joint->child_link_name),
                           X_BL * ToTransform(joint->parent_to_joint_origin_transform));
      }
    }
    const SimTK::MassProperties mass_properties = LumpedMassProperties(item.link->name, group);
    const double mass = mass_properties.getMass();
    info_.total_mass += mass;

    MobilizedBodyIndex index;
    if (!item.parent.isValid()) {
      MobilizedBody::Free free(matter_.updGround(), Transform(),
                               SimTK::Body::Rigid(mass_properties), Transform());
      index = free.getMobilizedBodyIndex();
    } else {
      const urdf::Joint& joint = *item.joint;
      const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (axis.norm() < 1e-9) {
        throw std::runtime_error("URDF joint '" + joint.name + "' has a zero axis");
      }
      const Rotation R_JZ(SimTK::UnitVec3(axis), SimTK::ZAxis);  // a rotation whose z is the axis
      MobilizedBody::Pin pin(matter_.updMobilizedBody(item.parent),
                             Transform(item.X_PJ.R() * R_JZ, item.X_PJ.p()),
                             SimTK::Body::Rigid(mass_properties), Transform(R_JZ, Vec3(0)));
      index = pin.getMobilizedBodyIndex();
      joints_by_name_[joint.name] = pin;
      urdf_joints_[joint.name] = item.link->parent_joint;
      if (joint.type == urdf::Joint::REVOLUTE && joint.limits) {
        SimTK::Force::MobilityLinearStop(
            forces_, pin, SimTK::MobilizerQIndex(0), settings_.joint_limit_stiffness,
            settings_.joint_limit_dissipation, joint.limits->lower, joint.limits->upper);
      }
    }
    for (const auto& [link, X_BL] : group) link_frames_[link->name] = {index, X_BL};
    for (const auto& [link, X_BL] : group) {
      for (const urdf::JointSharedPtr& joint : link->child_joints) {
        if (joint->type == urdf::Joint::FIXED) continue;
        if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
          throw std::runtime_error("URDF joint '" + joint->name +
                                   "' has an unsupported type (only revolute, continuous, fixed)");
        }
        pending.push_back({model.getLink(joint->child_link_name), index,
                           X_BL * ToTransform(joint->parent_to_joint_origin_transform), joint});
      }
    }
  }
  info_.num_mobilized_bodies = matter_.getNumBodies() - 1;
}

void A1Plant::Impl::MapJoints() {
  // Joints in plant order, their limits, the trunk and IMU frames.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int part = 0; part < kJointsPerLeg; ++part) {
      const int j = kJointsPerLeg * leg + part;
      const std::string name = model::kJointNames[j];
      const auto it = joints_by_name_.find(name);
      if (it == joints_by_name_.end()) {
        throw std::runtime_error("URDF has no revolute joint '" + name + "'");
      }
      joint_bodies_[j] = it->second;
      const urdf::Joint& joint = *urdf_joints_.at(name);
      info_.joint_names.push_back(name);
      const double inf = std::numeric_limits<double>::infinity();
      info_.lower_limit[j] = joint.limits ? joint.limits->lower : -inf;
      info_.upper_limit[j] = joint.limits ? joint.limits->upper : inf;
      info_.effort_limit[j] = joint.limits && joint.limits->effort > 0 ? joint.limits->effort : inf;
      info_.velocity_limit[j] =
          settings_.motor_speed_derating && joint.limits && joint.limits->velocity > 0
              ? joint.limits->velocity
              : inf;
      if (settings_.joint_dynamics_from_urdf && joint.dynamics) {
        info_.damping[j] = joint.dynamics->damping;
        info_.friction[j] = joint.dynamics->friction;
      }
    }
  }
  const LinkFrame& trunk = FindLink("trunk");
  trunk_body_ = matter_.updMobilizedBody(trunk.body);
  X_BT_ = trunk.X_BL;
  const auto imu = link_frames_.find("imu_link");
  X_BI_ = imu != link_frames_.end() && imu->second.body == trunk.body ? imu->second.X_BL : X_BT_;
}

void A1Plant::Impl::BuildContacts(const urdf::ModelInterface& model) {
  // Collision spheres: feet, and with body_contact knees, shoulders and the trunk corners.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const std::string foot_name = model::kFootLinkNames[leg];
    const LinkFrame& foot = FindLink(foot_name);
    double radius = 0.02;
    Vec3 p_BF = foot.X_BL.p();
    const urdf::LinkConstSharedPtr foot_link = model.getLink(foot_name);
    for (const urdf::CollisionSharedPtr& c : foot_link->collision_array) {
      if (c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
        radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
        p_BF = foot.X_BL * ToTransform(c->origin).p();
        break;
      }
    }
    foot_body_[leg] = foot.body;
    p_BF_[leg] = p_BF;
    info_.foot_radius[leg] = radius;
    spheres_.push_back({foot.body, p_BF, radius, leg});
    const LinkFrame& calf = FindLink(LegLinkName(leg, "calf"));
    calf_body_[leg] = calf.body;
    p_BK_[leg] = calf.X_BL.p();
    if (!settings_.body_contact) continue;
    spheres_.push_back({calf.body, calf.X_BL.p(), settings_.knee_sphere_radius, -1});
    const LinkFrame& thigh = FindLink(LegLinkName(leg, "thigh"));
    spheres_.push_back({thigh.body, thigh.X_BL.p(), settings_.shoulder_sphere_radius, -1});
  }
  if (settings_.body_contact) {
    const double big = std::numeric_limits<double>::infinity();
    Vec3 lo(big), hi(-big);
    const urdf::LinkConstSharedPtr trunk_link = model.getLink("trunk");
    for (const urdf::CollisionSharedPtr& c : trunk_link->collision_array) {
      if (c->geometry) ExtendBounds(*c->geometry, X_BT_ * ToTransform(c->origin), lo, hi);
    }
    if (!(lo[0] < hi[0])) {
      throw std::runtime_error("URDF link 'trunk' has no box/cylinder/sphere collision geometry");
    }
    const double r = settings_.trunk_sphere_radius;
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const double a = lo[k] + r, b = hi[k] - r;
        p[k] = (corner >> k) & 1 ? std::max(a, b) : std::min(a, b);
      }
      spheres_.push_back({trunk_body_.getMobilizedBodyIndex(), p, r, -1});
    }
  }
  const SimTK::ContactMaterial material(settings_.contact_stiffness, settings_.contact_dissipation,
                                        settings_.friction_coefficient,
                                        settings_.friction_coefficient, 0.0);
  contact_.setTransitionVelocity(settings_.friction_transition_velocity);
  ground_ordinal_ = matter_.updGround().updBody().addContactSurface(
      Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis)),
      SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
  const SimTK::ContactCliqueId robot_clique = SimTK::ContactSurface::createNewContactClique();
  for (const CollisionSphere& sphere : spheres_) {
    SimTK::ContactSurface surface(SimTK::ContactGeometry::Sphere(sphere.radius), material);
    surface.joinClique(robot_clique);
    const int ordinal = matter_.updMobilizedBody(sphere.body)
                            .updBody()
                            .addContactSurface(Transform(sphere.p_BS), surface);
    sphere_ordinals_.emplace_back(sphere.body, ordinal);
    if (settings_.visualize) {
      matter_.updMobilizedBody(sphere.body)
          .addBodyDecoration(Transform(sphere.p_BS),
                             SimTK::DecorativeSphere(sphere.radius)
                                 .setColor(sphere.foot >= 0 ? SimTK::Orange : SimTK::Gray));
    }
  }
}

void A1Plant::Impl::AddDecorations() {
  // Stick figure: a line on each parent body from its origin to the child joint.
  for (int j = 0; j < kNumJoints; ++j) {
    MobilizedBody& parent =
        matter_.updMobilizedBody(joint_bodies_[j].getParentMobilizedBody().getMobilizedBodyIndex());
    parent.addBodyDecoration(
        Transform(), SimTK::DecorativeLine(Vec3(0), joint_bodies_[j].getDefaultInboardFrame().p())
                         .setLineThickness(4)
                         .setColor(SimTK::Blue));
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    matter_.updMobilizedBody(foot_body_[leg])
        .addBodyDecoration(
            Transform(),
            SimTK::DecorativeLine(Vec3(0), p_BF_[leg]).setLineThickness(4).setColor(SimTK::Blue));
  }
}

void A1Plant::Impl::StartVisualizer() {
  // The Debian library is built without NDEBUG and would look for "simbody-visualizer_d".
  setenv("SIMBODY_VISUALIZER_NAME", "simbody-visualizer", 0);
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') {
    std::fprintf(stderr,
                 "quadmpc sim: visualize requested but DISPLAY is not set; running without\n");
  } else {
    try {
      visualizer_ = std::make_unique<SimTK::Visualizer>(system_);
      visualizer_->setMode(SimTK::Visualizer::Sampling);
      visualizer_->setDesiredFrameRate(30);
      visualizer_->setShowSimTime(true);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "quadmpc sim: visualizer unavailable (%s); running without\n", e.what());
      visualizer_.reset();
    }
  }
}

void A1Plant::Impl::Realize() {
  system_.realizeTopology();
  model_state_ = system_.getDefaultState();
  system_.realizeModel(model_state_);
  scratch_state_ = model_state_;
  info_.num_q = model_state_.getNQ();
  info_.num_u = model_state_.getNU();
  for (int j = 0; j < kNumJoints; ++j) {
    q_index_[j] = joint_bodies_[j].getFirstQIndex(model_state_);
    u_index_[j] = joint_bodies_[j].getFirstUIndex(model_state_);
  }
  surface_foot_.assign(tracker_.getNumSurfaces(), -1);
  surface_foot_.at(tracker_.getContactSurfaceIndex(MobilizedBodyIndex(0), ground_ordinal_)) = -2;
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const auto [body, ordinal] = sphere_ordinals_[i];
    surface_foot_.at(tracker_.getContactSurfaceIndex(body, ordinal)) = spheres_[i].foot;
  }
  mobility_forces_.resize(info_.num_u);
  mobility_forces_ = 0.0;
  watchdog_steps_ = static_cast<std::uint64_t>(
      std::max(1.0, std::round(settings_.watchdog_timeout / settings_.step_size)));
  integrator_ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system_, settings_.step_size);
  integrator_->setAllowInterpolation(false);
}

double A1Plant::Impl::LowestPointBelowTrunk(const JointVector& q, bool feet_only) const {
  State& s = scratch_state_;
  s.updQ() = model_state_.getQ();
  trunk_body_.setQToFitTransform(s, Transform());  // trunk body at the origin, level
  for (int j = 0; j < kNumJoints; ++j) s.updQ()[SimTK::QIndex(q_index_[j])] = q[j];
  system_.realize(s, Stage::Position);
  const double z_trunk = (trunk_body_.getBodyTransform(s) * X_BT_).p()[2];
  double lowest = std::numeric_limits<double>::infinity();
  for (const CollisionSphere& sphere : spheres_) {
    if (feet_only && sphere.foot < 0) continue;
    const double z =
        matter_.getMobilizedBody(sphere.body).findStationLocationInGround(s, sphere.p_BS)[2];
    lowest = std::min(lowest, z - sphere.radius);
  }
  return z_trunk - lowest;
}

void A1Plant::Impl::Reset(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& quat_WB,
                          const JointVector& q) {
  if (!p_WB.allFinite() || !quat_WB.coeffs().allFinite() || !q.allFinite() ||
      quat_WB.norm() < 1e-9) {
    throw std::invalid_argument(
        "A1Plant::Reset: the pose must be finite (and the quaternion nonzero)");
  }
  State s = model_state_;
  const Eigen::Quaterniond qn = quat_WB.normalized();
  const Transform X_WT(Rotation(SimTK::Quaternion(qn.w(), qn.x(), qn.y(), qn.z())),
                       Vec3(p_WB.x(), p_WB.y(), p_WB.z()));
  trunk_body_.setQToFitTransform(s, X_WT * ~X_BT_);
  for (int j = 0; j < kNumJoints; ++j) s.updQ()[SimTK::QIndex(q_index_[j])] = q[j];
  s.updU() = 0.0;
  s.setTime(0.0);
  system_.realize(s, Stage::Velocity);
  integrator_->initialize(s);
  step_count_ = 0;
  have_command_ = false;
  mode_ = MotorMode::kDamping;
  applied_tau_.setZero();
  push_force_applied_ = Vec3(0);
  v_WI_before_advance_ =
      trunk_body_.findStationVelocityInGround(integrator_->getState(), X_BI_.p());
  steps_in_advance_ = 0;
  UpdateSample();
}

CommandStatus A1Plant::Impl::SetCommand(const MotorCommand& c) {
  CommandStatus status = CommandStatus::kAccepted;
  if (!c.tau_ff.allFinite() || !c.q_des.allFinite() || !c.qd_des.allFinite() || !c.kp.allFinite() ||
      !c.kd.allFinite()) {
    status = CommandStatus::kRejectedNonFinite;
  } else if ((c.kp.array() < 0.0).any() || (c.kd.array() < 0.0).any()) {
    status = CommandStatus::kRejectedNegativeGain;
  } else if ((c.kp.array() > settings_.max_kp).any() || (c.kd.array() > settings_.max_kd).any() ||
             (c.q_des.array().abs() > settings_.max_abs_q_des).any() ||
             (c.qd_des.array().abs() > settings_.max_abs_qd_des).any()) {
    status = CommandStatus::kRejectedOutOfRange;
  }
  switch (status) {
    case CommandStatus::kAccepted:
      command_ = c;
      have_command_ = true;
      command_step_ = step_count_;
      ++counters_.commands_accepted;
      break;
    case CommandStatus::kRejectedNonFinite:
      ++counters_.rejected_non_finite;
      break;
    case CommandStatus::kRejectedNegativeGain:
      ++counters_.rejected_negative_gain;
      break;
    case CommandStatus::kRejectedOutOfRange:
      ++counters_.rejected_out_of_range;
      break;
  }
  if (status != CommandStatus::kAccepted) ++counters_.commands_rejected;
  return status;
}

void A1Plant::Impl::StepOnce() {
  State& s = integrator_->updAdvancedState();
  system_.realize(s, Stage::Velocity);
  const double t = s.getTime();

  const MotorMode previous = mode_;
  mode_ = have_command_ && step_count_ - command_step_ < watchdog_steps_ ? MotorMode::kCommanded
                                                                         : MotorMode::kDamping;
  if (previous == MotorMode::kCommanded && mode_ == MotorMode::kDamping) ++counters_.watchdog_trips;

  const SimTK::Vector& q = s.getQ();
  const SimTK::Vector& u = s.getU();
  for (int j = 0; j < kNumJoints; ++j) {
    const double qj = q[q_index_[j]];
    const double uj = u[u_index_[j]];
    double tau = mode_ == MotorMode::kCommanded
                     ? command_.tau_ff[j] + command_.kp[j] * (command_.q_des[j] - qj) +
                           command_.kd[j] * (command_.qd_des[j] - uj)
                     : -settings_.watchdog_damping * uj;
    tau = std::clamp(tau, -info_.effort_limit[j], info_.effort_limit[j]);
    if (tau * uj >
        0.0) {  // driving: the available torque falls linearly to 0 at the velocity limit
      const double available =
          info_.effort_limit[j] * std::max(0.0, 1.0 - std::abs(uj) / info_.velocity_limit[j]);
      if (std::abs(tau) > available) tau = std::copysign(available, tau);
    }
    applied_tau_[j] = tau;
    const double passive = -info_.damping[j] * uj -
                           info_.friction[j] * std::tanh(uj / settings_.joint_friction_velocity);
    mobility_forces_[u_index_[j]] = tau + passive;
  }
  discrete_forces_->setAllMobilityForces(s, mobility_forces_);

  Vec3 push(0);
  for (const Push& p : settings_.pushes) {
    if (t >= p.start_time && t < p.start_time + p.duration) {
      push += Vec3(p.force_W.x(), p.force_W.y(), p.force_W.z());
    }
  }
  if (push != push_force_applied_) {
    discrete_forces_->setOneBodyForce(s, trunk_body_, SimTK::SpatialVec(Vec3(0), Vec3(0)));
    discrete_forces_->addForceToBodyPoint(s, trunk_body_, X_BT_.p(), push);
    push_force_applied_ = push;
  }

  if (settings_.platform.enabled()) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const MobilizedBody& foot = matter_.getMobilizedBody(foot_body_[leg]);
      Vec3 p_W_contact;
      const Vec3 f_W = PlatformForce(s, leg, &p_W_contact);
      discrete_forces_->setOneBodyForce(s, foot, SimTK::SpatialVec(Vec3(0), Vec3(0)));
      if (f_W != Vec3(0)) {
        discrete_forces_->addForceToBodyPoint(s, foot,
                                              foot.findStationAtGroundPoint(s, p_W_contact), f_W);
      }
    }
  }

  const double t_next = static_cast<double>(step_count_ + 1) * settings_.step_size;
  // The first stepTo after initialize() returns without advancing, hence the loop.
  while (integrator_->getTime() < t_next - 1e-3 * settings_.step_size) {
    (void)integrator_->stepTo(t_next, t_next);
  }
  ++step_count_;
}

Vec3 A1Plant::Impl::PlatformForce(const State& s, int leg, Vec3* p_W_contact) const {
  const Platform& platform = settings_.platform;
  const MobilizedBody& foot = matter_.getMobilizedBody(foot_body_[leg]);
  const Vec3 p = foot.findStationLocationInGround(s, p_BF_[leg]);
  const double r = info_.foot_radius[leg];
  // The box is x_min..x_max, every y, 0..height: the problem is the (x, z) plane. The
  // point of the box nearest the sphere's centre, or, for a centre inside, the nearest face.
  Vec3 normal_W;
  double depth = 0.0;
  const double cx = std::clamp(p[0], platform.x_min, platform.x_max);
  const double cz = std::clamp(p[2], 0.0, platform.height);
  if (cx != p[0] || cz != p[2]) {
    const Vec3 gap(p[0] - cx, 0.0, p[2] - cz);
    const double distance = gap.norm();
    if (distance >= r) return Vec3(0);
    depth = r - distance;
    normal_W = gap / distance;
    *p_W_contact = Vec3(cx, p[1], cz);
  } else {
    const double to_top = platform.height - p[2];
    const double to_front = p[0] - platform.x_min;
    const double to_back = platform.x_max - p[0];
    const double nearest = std::min({to_top, to_front, to_back});
    normal_W = nearest == to_top     ? Vec3(0, 0, 1)
               : nearest == to_front ? Vec3(-1, 0, 0)
                                     : Vec3(1, 0, 0);
    depth = r + nearest;
    *p_W_contact = p + nearest * normal_W;
  }
  // The foot's material point at the contact: a foot rolling on the top does not slip
  // (its centre's velocity, ω × r of rolling, would be braked as a slip).
  const Vec3 v =
      foot.findStationVelocityInGround(s, foot.findStationAtGroundPoint(s, *p_W_contact));
  const double v_normal = ~v * normal_W;
  // Hertz with Hunt-Crossley dissipation, both surfaces of the contact material, combined as
  // Simbody's compliant contact does for a sphere on the ground: E* = (E^(2/3) / 2)^(3/2).
  const double stiffness = settings_.contact_stiffness / std::pow(2.0, 1.5);
  const double elastic = 4.0 / 3.0 * stiffness * std::sqrt(r) * depth * std::sqrt(depth);
  const double pressing =
      std::max(0.0, elastic * (1.0 - 1.5 * settings_.contact_dissipation * v_normal));
  // Coulomb friction in the tangent plane, linear below the transition velocity.
  const Vec3 v_tangent = v - v_normal * normal_W;
  const double slip = v_tangent.norm();
  const Vec3 friction = -settings_.friction_coefficient * pressing /
                        std::max(slip, settings_.friction_transition_velocity) * v_tangent;
  return pressing * normal_W + friction;
}

void A1Plant::Impl::Advance(int num_steps) {
  v_WI_before_advance_ =
      trunk_body_.findStationVelocityInGround(integrator_->getState(), X_BI_.p());
  for (int i = 0; i < num_steps; ++i) StepOnce();
  steps_in_advance_ = num_steps;
  UpdateSample();
  if (visualizer_) visualizer_->report(integrator_->getState());
}

void A1Plant::Impl::UpdateSample() {
  const State& s = integrator_->getState();
  system_.realize(s, Stage::Velocity);
  PlantSample& out = sample_;
  out.time = s.getTime();
  out.step_count = step_count_;
  out.motor_mode = mode_;

  const Transform X_WT = trunk_body_.getBodyTransform(s) * X_BT_;
  const Vec3 w_W = trunk_body_.getBodyAngularVelocity(s);
  const Vec3 v_W = trunk_body_.findStationVelocityInGround(s, X_BT_.p());
  const SimTK::Vec4 quat = X_WT.R().convertRotationToQuaternion();
  const Vec3 w_B = ~X_WT.R() * w_W;
  out.p_WB = Eigen::Vector3d(X_WT.p()[0], X_WT.p()[1], X_WT.p()[2]);
  out.quat_WB = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]);
  out.v_WB_W = Eigen::Vector3d(v_W[0], v_W[1], v_W[2]);
  out.w_WB_W = Eigen::Vector3d(w_W[0], w_W[1], w_W[2]);
  out.w_WB_B = Eigen::Vector3d(w_B[0], w_B[1], w_B[2]);

  for (int j = 0; j < kNumJoints; ++j) {
    out.q[j] = s.getQ()[q_index_[j]];
    out.qd[j] = s.getU()[u_index_[j]];
  }
  out.tau = applied_tau_;

  // IMU: the specific force is the station's mean acceleration over the last Advance()
  // (the control period: its velocity change over that time) minus gravity, in the IMU
  // frame — what an accelerometer that integrates between its samples reads. (The last
  // physics step's acceleration alone aliased the contact's stiff transients: a bound's
  // push-off read tens of m/s² that the period did not have.)
  const Rotation R_WI = trunk_body_.getBodyRotation(s) * X_BI_.R();
  const Vec3 v_WI = trunk_body_.findStationVelocityInGround(s, X_BI_.p());
  const Vec3 a_WI = steps_in_advance_ > 0
                        ? (v_WI - v_WI_before_advance_) / (steps_in_advance_ * settings_.step_size)
                        : Vec3(0);
  const Vec3 specific_force_I = ~R_WI * (a_WI - Vec3(0, 0, -settings_.gravity));
  const Vec3 gyro_I = ~R_WI * w_W;
  const SimTK::Vec4 quat_I = R_WI.convertRotationToQuaternion();
  out.imu_gyro_B = Eigen::Vector3d(gyro_I[0], gyro_I[1], gyro_I[2]);
  out.imu_accel_B = Eigen::Vector3d(specific_force_I[0], specific_force_I[1], specific_force_I[2]);
  out.imu_quat_WI = Eigen::Quaterniond(quat_I[0], quat_I[1], quat_I[2], quat_I[3]);

  // Contacts: the ground normal force on each robot sphere.
  out.foot_normal_force.setZero();
  out.body_normal_force = 0.0;
  const int num_forces = contact_.getNumContactForces(s);
  const SimTK::ContactSnapshot& contacts = tracker_.getActiveContacts(s);
  for (int i = 0; i < num_forces; ++i) {
    const SimTK::ContactForce& force = contact_.getContactForce(s, i);
    const SimTK::Contact& c = contacts.getContactById(force.getContactId());
    const double fz_on_2 = force.getForceOnSurface2()[1][2];
    const int owner1 = surface_foot_[c.getSurface1()];
    const int robot = owner1 == -2 ? surface_foot_[c.getSurface2()] : owner1;
    const double fz = owner1 == -2 ? fz_on_2 : -fz_on_2;
    if (robot >= 0) {
      out.foot_normal_force[robot] += fz;
    } else {
      out.body_normal_force += fz;
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (settings_.platform.enabled()) {
      Vec3 p_W_contact;
      out.foot_normal_force[leg] += PlatformForce(s, leg, &p_W_contact)[2];
    }
    out.foot_contact[leg] = out.foot_normal_force[leg] > settings_.contact_force_threshold;
    const Vec3 p =
        matter_.getMobilizedBody(foot_body_[leg]).findStationLocationInGround(s, p_BF_[leg]);
    out.p_WF[leg] = Eigen::Vector3d(p[0], p[1], p[2]);
    const Vec3 k =
        matter_.getMobilizedBody(calf_body_[leg]).findStationLocationInGround(s, p_BK_[leg]);
    out.p_WK[leg] = Eigen::Vector3d(k[0], k[1], k[2]);
  }
}

// ---------------------------------------------------------------------------------------

A1Plant::A1Plant(const PlantSettings& settings) : impl_(std::make_unique<Impl>(settings)) {
  Reset(StartPose::kStanding);
}

A1Plant::~A1Plant() = default;

void A1Plant::Reset(StartPose pose) {
  const JointVector q =
      JointPoseFromLeg(pose == StartPose::kStanding ? kStandJointPose : kLyingJointPose);
  const double height = impl_->LowestPointBelowTrunk(q, /*feet_only=*/false);
  Reset(Eigen::Vector3d(0, 0, height), Eigen::Quaterniond::Identity(), q);
}

void A1Plant::Reset(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& quat_WB,
                    const JointVector& q) {
  impl_->Reset(p_WB, quat_WB, q);
}

CommandStatus A1Plant::SetCommand(const MotorCommand& command) {
  return impl_->SetCommand(command);
}

void A1Plant::Advance(int num_steps) { impl_->Advance(num_steps); }

const PlantSample& A1Plant::sample() const { return impl_->sample_; }
const PlantCounters& A1Plant::counters() const { return impl_->counters_; }
const PlantInfo& A1Plant::info() const { return impl_->info_; }
const PlantSettings& A1Plant::settings() const { return impl_->settings_; }
double A1Plant::time() const { return impl_->sample_.time; }
bool A1Plant::visualizer_active() const { return impl_->visualizer_ != nullptr; }

double A1Plant::StandingHeight(const JointVector& q) const {
  return impl_->LowestPointBelowTrunk(q, /*feet_only=*/true);
}

JointVector JointPoseFromLeg(const std::array<double, kJointsPerLeg>& leg_pose) {
  JointVector q;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int part = 0; part < kJointsPerLeg; ++part) q[kJointsPerLeg * leg + part] = leg_pose[part];
    q[kJointsPerLeg * leg] = model::LeftSign(leg) * leg_pose[0];  // mirror the right side
  }
  return q;
}

MotorCommand PoseHoldCommand(const JointVector& q_des, double kp, double kd) {
  MotorCommand c;
  c.q_des = q_des;
  c.kp.setConstant(kp);
  c.kd.setConstant(kd);
  return c;
}

}  // namespace quadmpc::sim
