#include "service/gait/gait_pattern.h"

#include <cmath>

namespace quadmpc::gait {

std::string_view ToString(GaitType type) {
  switch (type) {
    case GaitType::kStand:
      return "stand";
    case GaitType::kTrot:
      return "trot";
    case GaitType::kWalk:
      return "walk";
    case GaitType::kPace:
      return "pace";
    case GaitType::kBound:
      return "bound";
    case GaitType::kPronk:
      return "pronk";
    case GaitType::kGallop:
      return "gallop";
  }
  return "unknown";
}

bool ParseGaitType(std::string_view name, GaitType* type) {
  for (int i = 0; i < kNumGaitTypes; ++i) {
    const auto candidate = static_cast<GaitType>(i);
    if (ToString(candidate) == name) {
      *type = candidate;
      return true;
    }
  }
  return false;
}

GaitPattern MakeGaitPattern(GaitType type, double period) {
  GaitPattern p;
  p.type = type;
  p.period = period;
  p.duty = kDefaultDuty[static_cast<int>(type)];
  switch (type) {
    case GaitType::kStand:
      p.offset = {0.0, 0.0, 0.0, 0.0};
      break;
    case GaitType::kTrot:
      p.offset = {0.0, 0.5, 0.5, 0.0};
      break;
    case GaitType::kWalk:
      p.offset = {0.25, 0.75, 0.5, 0.0};
      break;
    case GaitType::kPace:
      p.offset = {0.0, 0.5, 0.0, 0.5};
      break;
    case GaitType::kBound:
      p.offset = {0.0, 0.0, 0.5, 0.5};
      break;
    case GaitType::kPronk:
      p.offset = {0.0, 0.0, 0.0, 0.0};
      break;
    case GaitType::kGallop:
      p.offset = {0.4, 0.5, 0.0, 0.9};
      break;
  }
  return p;
}

GaitPattern MakeGaitPattern(GaitType type, double period, double duty) {
  GaitPattern p = MakeGaitPattern(type, period);
  if (type != GaitType::kStand) p.duty = duty;
  return p;
}

double LegPhase(const GaitPattern& pattern, int leg, double global_phase) {
  double psi = global_phase + pattern.offset[leg];
  psi -= std::floor(psi);
  return psi;
}

bool NominalStance(const GaitPattern& pattern, int leg, double global_phase) {
  return pattern.duty >= 1.0 || LegPhase(pattern, leg, global_phase) < pattern.duty;
}

}  // namespace quadmpc::gait
