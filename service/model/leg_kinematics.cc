#include "service/model/leg_kinematics.h"

#include <cmath>

#include <Eigen/Geometry>

namespace quadmpc::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Slack on the cosines of the IK before a target counts as out of reach.
constexpr double kReachSlack = 1e-9;
// Slack on the joint limits before a solution counts as violating them, rad.
constexpr double kLimitSlack = 1e-12;

// Rotation of a vector about x / y by angle (c = cos, s = sin).
Eigen::Vector3d RotX(double c, double s, const Eigen::Vector3d& v) {
  return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
}
Eigen::Vector3d RotY(double c, double s, const Eigen::Vector3d& v) {
  return {c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z()};
}
// e_x x v and e_y x v.
Eigen::Vector3d CrossX(const Eigen::Vector3d& v) { return {0.0, -v.z(), v.y()}; }
Eigen::Vector3d CrossY(const Eigen::Vector3d& v) { return {v.z(), 0.0, -v.x()}; }

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Distance of x outside [lo, hi] (0 inside).
double Violation(double x, double lo, double hi) {
  return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

// Of the angles q + 2 pi k, the one inside [lo, hi] nearest `seed`; if none is inside,
// the one nearest the interval (then nearest the seed).
double WrapToward(double q, double seed, double lo, double hi) {
  const double k0 = std::round((seed - q) / kTwoPi);
  double best = q + k0 * kTwoPi;
  double best_violation = Violation(best, lo, hi);
  double best_distance = std::abs(best - seed);
  for (double dk = -2.0; dk <= 2.0; dk += 1.0) {
    const double candidate = q + (k0 + dk) * kTwoPi;
    const double violation = Violation(candidate, lo, hi);
    const double distance = std::abs(candidate - seed);
    if (violation < best_violation - kLimitSlack ||
        (std::abs(violation - best_violation) <= kLimitSlack && distance < best_distance)) {
      best = candidate;
      best_violation = violation;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace

void FootPositionAndJacobianInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg, Eigen::Vector3d* p_BF,
                                   Eigen::Matrix3d* J_B) {
  const LegDescription& d = desc.leg(leg);
  const Eigen::Vector3d theta = d.axis_sign.cwiseProduct(q_leg);
  const double c0 = std::cos(theta(0)), s0 = std::sin(theta(0));
  const double c1 = std::cos(theta(1)), s1 = std::sin(theta(1));
  const double c2 = std::cos(theta(2)), s2 = std::sin(theta(2));
  const Eigen::Vector3d f_T = RotY(c2, s2, d.p_CF);  // foot from the calf joint, thigh axes
  const Eigen::Vector3d u = d.p_TC + f_T;            // foot from the thigh joint, thigh axes
  const Eigen::Vector3d u_H = RotY(c1, s1, u);       // same, hip axes
  const Eigen::Vector3d v = d.p_HT + u_H;            // foot from the hip joint, hip axes
  if (p_BF != nullptr) *p_BF = d.p_BH + RotX(c0, s0, v);
  if (J_B != nullptr) {
    J_B->col(0) = d.axis_sign(0) * RotX(c0, s0, CrossX(v));
    J_B->col(1) = d.axis_sign(1) * RotX(c0, s0, CrossY(u_H));
    J_B->col(2) = d.axis_sign(2) * RotX(c0, s0, RotY(c1, s1, CrossY(f_T)));
  }
}

Eigen::Vector3d FootPositionInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg) {
  Eigen::Vector3d p;
  FootPositionAndJacobianInBody(desc, leg, q_leg, &p, nullptr);
  return p;
}

Eigen::Matrix3d FootJacobianInBody(const RobotDescription& desc, int leg,
                                   const LegJointVector& q_leg) {
  Eigen::Matrix3d J;
  FootPositionAndJacobianInBody(desc, leg, q_leg, nullptr, &J);
  return J;
}

FootPositions FootPositionsInBody(const RobotDescription& desc, const JointVector& q) {
  FootPositions p;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p.col(leg) = FootPositionInBody(desc, leg, q.segment<kJointsPerLeg>(kJointsPerLeg * leg));
  }
  return p;
}

const char* ToString(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kOutOfReach:
      return "out of reach";
    case IkStatus::kJointLimit:
      return "joint limit";
    case IkStatus::kNonFiniteInput:
      return "non-finite input";
  }
  return "unknown";
}

IkStatus InverseKinematics(const RobotDescription& desc, int leg, const Eigen::Vector3d& p_target_B,
                           const LegJointVector& q_seed, LegJointVector* q_out) {
  const LegDescription& d = desc.leg(leg);
  Eigen::Vector3d lo, hi;
  for (int role = 0; role < kJointsPerLeg; ++role) {
    lo(role) = d.joints[role].limits.lower;
    hi(role) = d.joints[role].limits.upper;
  }

  if (!p_target_B.allFinite() || !q_seed.allFinite()) {
    for (int role = 0; role < kJointsPerLeg; ++role) {
      double fallback = std::isfinite(lo(role)) && std::isfinite(hi(role))
                            ? 0.5 * (lo(role) + hi(role))
                            : Clamp(0.0, lo(role), hi(role));
      (*q_out)(role) =
          std::isfinite(q_seed(role)) ? Clamp(q_seed(role), lo(role), hi(role)) : fallback;
    }
    return IkStatus::kNonFiniteInput;
  }

  // Work in the effective angles theta = axis_sign .* q (axes +x, +y, +y).
  const Eigen::Vector3d theta_seed = d.axis_sign.cwiseProduct(q_seed);
  const Eigen::Vector3d r = p_target_B - d.p_BH;
  const double D = d.hip_offset();
  bool out_of_reach = false;

  // Hip: the y component of Rx(-theta0) r must equal D:
  // r_y cos(theta0) + r_z sin(theta0) = rho cos(theta0 - beta) = D.
  const double rho = std::hypot(r.y(), r.z());
  double beta, cos_gamma;
  if (rho < 1e-12) {
    beta = theta_seed(0);
    cos_gamma = std::abs(D) < 1e-12 ? 1.0 : 2.0;
  } else {
    beta = std::atan2(r.z(), r.y());
    cos_gamma = D / rho;
  }
  if (std::abs(cos_gamma) > 1.0 + kReachSlack) out_of_reach = true;
  const double gamma = std::acos(Clamp(cos_gamma, -1.0, 1.0));

  // Sagittal two-link: in complex form w = x + i z, Ry(theta) w = exp(-i theta) w, and
  // w_target = exp(-i theta1) (a + exp(-i theta2) b) with a = p_TC, b = p_CF in x-z.
  const double L1 = std::hypot(d.p_TC.x(), d.p_TC.z());
  const double L2 = std::hypot(d.p_CF.x(), d.p_CF.z());
  const double alpha1 = std::atan2(d.p_TC.z(), d.p_TC.x());
  const double alpha2 = std::atan2(d.p_CF.z(), d.p_CF.x());

  // Candidates: 2 hip branches x 2 knee branches. Prefer, in order: reachable (planar
  // cosine within [-1, 1]), inside the joint limits, nearest the seed.
  LegJointVector best = LegJointVector::Zero();
  double best_reach = 0.0, best_violation = 0.0, best_distance = 0.0;
  bool have_best = false;
  for (int hip_branch = 0; hip_branch < 2; ++hip_branch) {
    const double theta0 = hip_branch == 0 ? beta + gamma : beta - gamma;
    const double c0 = std::cos(theta0), s0 = std::sin(theta0);
    const Eigen::Vector3d r_H = RotX(c0, -s0, r);  // Rx(-theta0) r
    const double wx = r_H.x() - d.p_HT.x();
    const double wz = r_H.z() - d.p_HT.z();
    const double w2 = wx * wx + wz * wz;
    const double cos_phi = (w2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
    const double reach = std::abs(cos_phi) > 1.0 + kReachSlack ? std::abs(cos_phi) - 1.0 : 0.0;
    const double phi_abs = std::acos(Clamp(cos_phi, -1.0, 1.0));
    for (int knee_branch = 0; knee_branch < 2; ++knee_branch) {
      const double phi = knee_branch == 0 ? phi_abs : -phi_abs;
      const double theta2 = alpha2 - alpha1 - phi;
      const double theta1 =
          alpha1 + std::atan2(L2 * std::sin(phi), L1 + L2 * std::cos(phi)) - std::atan2(wz, wx);
      const Eigen::Vector3d theta(theta0, theta1, theta2);
      LegJointVector q;
      double violation = 0.0;
      for (int role = 0; role < kJointsPerLeg; ++role) {
        // q = sign * theta, wrapped by 2 pi toward the seed and into the limits.
        q(role) = WrapToward(d.axis_sign(role) * theta(role), q_seed(role), lo(role), hi(role));
        violation += Violation(q(role), lo(role), hi(role));
      }
      const double distance = (q - q_seed).squaredNorm();
      bool better = !have_best;
      if (!better && reach != best_reach) {
        better = reach < best_reach;
      } else if (!better && std::abs(violation - best_violation) > kLimitSlack) {
        better = violation < best_violation;
      } else if (!better) {
        better = distance < best_distance;
      }
      if (better) {
        best = q;
        best_reach = reach;
        best_violation = violation;
        best_distance = distance;
        have_best = true;
      }
    }
  }
  out_of_reach = out_of_reach || best_reach > 0.0;
  if (!out_of_reach && best_violation <= kLimitSlack) {
    *q_out = best;
    return IkStatus::kOk;
  }

  // No exact in-limit solution: project onto the limits joint by joint, re-solving the
  // rest each time. Hip clamped; knee from the sagittal two-link (both branches), clamped;
  // thigh re-aimed so the foot lies on the ray from the thigh joint to the target, clamped.
  // Keeps the candidate whose foot is nearest the target.
  const double q0 = Clamp(best(0), lo(0), hi(0));
  const double theta0 = d.axis_sign(0) * q0;
  const Eigen::Vector3d r_H = RotX(std::cos(theta0), -std::sin(theta0), r);
  const double wx = r_H.x() - d.p_HT.x();
  const double wz = r_H.z() - d.p_HT.z();
  const double cos_phi = (wx * wx + wz * wz - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
  const double phi_abs = std::acos(Clamp(cos_phi, -1.0, 1.0));
  double best_error = 0.0;
  bool have_repaired = false;
  for (int knee_branch = 0; knee_branch < 2; ++knee_branch) {
    const double phi = knee_branch == 0 ? phi_abs : -phi_abs;
    LegJointVector q;
    q(0) = q0;
    q(2) = Clamp(WrapToward(d.axis_sign(2) * (alpha2 - alpha1 - phi), q_seed(2), lo(2), hi(2)),
                 lo(2), hi(2));
    const double theta2 = d.axis_sign(2) * q(2);
    // u = a + Ry(theta2) b in the x-z plane; theta1 = arg(u) - arg(w).
    const double ux = d.p_TC.x() + std::cos(theta2) * d.p_CF.x() + std::sin(theta2) * d.p_CF.z();
    const double uz = d.p_TC.z() - std::sin(theta2) * d.p_CF.x() + std::cos(theta2) * d.p_CF.z();
    const double theta1 = std::atan2(uz, ux) - std::atan2(wz, wx);
    q(1) = Clamp(WrapToward(d.axis_sign(1) * theta1, q_seed(1), lo(1), hi(1)), lo(1), hi(1));
    const double error = (FootPositionInBody(desc, leg, q) - p_target_B).squaredNorm();
    if (!have_repaired || error < best_error) {
      *q_out = q;
      best_error = error;
      have_repaired = true;
    }
  }
  return out_of_reach ? IkStatus::kOutOfReach : IkStatus::kJointLimit;
}

LegChainPoses EvaluateLegChain(const RobotDescription& desc, int leg, const LegJointVector& q_leg) {
  const LegDescription& d = desc.leg(leg);
  LegChainPoses out;
  Eigen::Matrix3d R_BP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BP = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kJointsPerLeg> axis_B, origin_B;
  for (int role = 0; role < kJointsPerLeg; ++role) {
    const JointDescription& j = d.joints[role];
    const Eigen::Matrix3d R_BJ = R_BP * j.R_PJ;
    const Eigen::Vector3d p_BJ = p_BP + R_BP * j.p_PJ;
    axis_B[role] = R_BJ * j.axis_J;
    origin_B[role] = p_BJ;
    out.R_BL[role] = R_BJ * Eigen::AngleAxisd(q_leg(role), j.axis_J).toRotationMatrix();
    out.p_BL[role] = p_BJ;
    R_BP = out.R_BL[role];
    p_BP = out.p_BL[role];
  }
  out.p_BF = p_BP + R_BP * d.p_CF;
  for (int role = 0; role < kJointsPerLeg; ++role) {
    out.J_B.col(role) = axis_B[role].cross(out.p_BF - origin_B[role]);
  }
  return out;
}

LegJointVector LegGravityTorque(const RobotDescription& desc, int leg, const LegJointVector& q_leg,
                                const Eigen::Vector3d& g_B) {
  const LegDescription& d = desc.leg(leg);
  const LegChainPoses chain = EvaluateLegChain(desc, leg, q_leg);
  LegJointVector tau = LegJointVector::Zero();
  for (int c = 0; c < kJointsPerLeg; ++c) {
    const BodyInertia& body = d.bodies[c];
    if (body.mass <= 0.0) continue;
    const Eigen::Vector3d p_c = chain.p_BL[c] + chain.R_BL[c] * body.p_LCom;
    const Eigen::Vector3d weight = body.mass * g_B;
    // Joint `role` moves body c (c >= role) about its axis through its origin.
    for (int role = 0; role <= c; ++role) {
      const Eigen::Vector3d axis = chain.R_BL[role] * d.joints[role].axis_J;
      tau(role) -= axis.cross(p_c - chain.p_BL[role]).dot(weight);
    }
  }
  return tau;
}

}  // namespace quadmpc::model
