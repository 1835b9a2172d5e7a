// Leg and joint indexing shared by the controller, the sim and every client.
//
// Legs are numbered in Unitree's order FR, FL, RR, RL (0..3); each leg has the joints
// hip (abduction, about x), thigh (about y) and calf (knee, about y), so the 12 joints of
// the robot are indexed JointIndex(leg, role) = 3 * leg + role. URDF names follow the
// Unitree convention: "<LEG>_<role>_joint" (e.g. "RL_calf_joint") and a foot link
// "<LEG>_foot" (or a fixed joint "<LEG>_foot_fixed"). urdfdom and Simbody order joints
// alphabetically (FL, FR, RL, RR): always map by name, never by position.
//
// Header only, constexpr, no allocation.
#pragma once

#include <array>

namespace quadmpc::model {

inline constexpr int kNumLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kNumJoints = kNumLegs * kJointsPerLeg;  // 12

/// Leg indices (Unitree order).
inline constexpr int kFR = 0;  ///< front right
inline constexpr int kFL = 1;  ///< front left
inline constexpr int kRR = 2;  ///< rear right
inline constexpr int kRL = 3;  ///< rear left

/// Joint roles within a leg.
inline constexpr int kHip = 0;    ///< abduction/adduction, axis x
inline constexpr int kThigh = 1;  ///< hip flexion, axis y
inline constexpr int kCalf = 2;   ///< knee, axis y

inline constexpr std::array<const char*, kNumLegs> kLegNames = {"FR", "FL", "RR", "RL"};
inline constexpr std::array<const char*, kJointsPerLeg> kJointRoleNames = {"hip", "thigh", "calf"};
/// URDF joint names in joint-index order (index = 3 * leg + role).
inline constexpr std::array<const char*, kNumJoints> kJointNames = {
    "FR_hip_joint", "FR_thigh_joint", "FR_calf_joint",  //
    "FL_hip_joint", "FL_thigh_joint", "FL_calf_joint",  //
    "RR_hip_joint", "RR_thigh_joint", "RR_calf_joint",  //
    "RL_hip_joint", "RL_thigh_joint", "RL_calf_joint"};
/// URDF foot link names, and the fixed joints that attach them to the calves.
inline constexpr std::array<const char*, kNumLegs> kFootLinkNames = {"FR_foot", "FL_foot",
                                                                     "RR_foot", "RL_foot"};
inline constexpr std::array<const char*, kNumLegs> kFootJointNames = {
    "FR_foot_fixed", "FL_foot_fixed", "RR_foot_fixed", "RL_foot_fixed"};

/// Joint index 0..11 of role (kHip, kThigh, kCalf) on leg (kFR..kRL).
constexpr int JointIndex(int leg, int role) { return kJointsPerLeg * leg + role; }
/// Leg (0..3) and role (0..2) of a joint index 0..11.
constexpr int LegOfJoint(int joint) { return joint / kJointsPerLeg; }
constexpr int RoleOfJoint(int joint) { return joint % kJointsPerLeg; }

/// +1 for the front legs (FR, FL), -1 for the rear legs.
constexpr double FrontSign(int leg) { return leg < 2 ? 1.0 : -1.0; }
/// +1 for the left legs (FL, RL), -1 for the right legs.
constexpr double LeftSign(int leg) { return (leg % 2 == 1) ? 1.0 : -1.0; }

static_assert(JointIndex(kRL, kCalf) == 11);
static_assert(LegOfJoint(7) == kRR && RoleOfJoint(7) == kThigh);

}  // namespace quadmpc::model
