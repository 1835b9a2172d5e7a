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
  switch (type) {
    case GaitType::kStand:
      p.duty = 1.0;
      p.offset = {0.0, 0.0, 0.0, 0.0};
      break;
    case GaitType::kTrot:
      p.duty = 0.5;
      p.offset = {0.0, 0.5, 0.5, 0.0};
      break;
    case GaitType::kWalk:
      p.duty = 0.75;
      p.offset = {0.25, 0.75, 0.5, 0.0};
      break;
    case GaitType::kPace:
      p.duty = 0.5;
      p.offset = {0.0, 0.5, 0.0, 0.5};
      break;
    case GaitType::kBound:
      p.duty = 0.5;
      p.offset = {0.0, 0.0, 0.5, 0.5};
      break;
    case GaitType::kPronk:
      p.duty = 0.7;
      p.offset = {0.0, 0.0, 0.0, 0.0};
      break;
    case GaitType::kGallop:
      p.duty = 0.6;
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

std::array<double, kNumGaitTypes> DefaultDuties() {
  std::array<double, kNumGaitTypes> duty{};
  for (int i = 0; i < kNumGaitTypes; ++i) {
    duty[i] = MakeGaitPattern(static_cast<GaitType>(i), 1.0).duty;
  }
  return duty;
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
