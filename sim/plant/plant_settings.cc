#include "sim/plant/plant_settings.h"

#include <cmath>
#include <sstream>

namespace quadmpc::sim {
namespace {

// Appends "<name> must be in <lo_bracket>lo, hi<hi_bracket>, got v" when v is outside.
void CheckRange(std::vector<std::string>& errors, const char* name, double value, double lo,
                double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (ok) return;
  std::ostringstream os;
  os << name << " must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]")
     << ", got " << value;
  errors.push_back(os.str());
}

void CheckPositive(std::vector<std::string>& errors, const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream os;
  os << name << " must be > 0, got " << value;
  errors.push_back(os.str());
}

}  // namespace

std::vector<std::string> PlantSettings::Validate() const {
  std::vector<std::string> e;
  if (urdf_path.empty()) e.push_back("urdf_path must name a URDF file, got an empty path");
  CheckRange(e, "step_size", step_size, 0.0, 1e-3, true, false);
  CheckRange(e, "gravity", gravity, 0.0, 20.0, false, false);
  CheckRange(e, "friction_coefficient", friction_coefficient, 0.0, 3.0, false, false);
  CheckRange(e, "contact_stiffness", contact_stiffness, 1e5, 1e10, false, false);
  CheckRange(e, "contact_dissipation", contact_dissipation, 0.0, 100.0, false, false);
  CheckRange(e, "friction_transition_velocity", friction_transition_velocity, 0.0, 1.0, true,
             false);
  CheckRange(e, "contact_force_threshold", contact_force_threshold, 0.0, 1000.0, false, false);
  CheckRange(e, "trunk_sphere_radius", trunk_sphere_radius, 0.0, 0.1, true, false);
  CheckRange(e, "knee_sphere_radius", knee_sphere_radius, 0.0, 0.1, true, false);
  CheckRange(e, "shoulder_sphere_radius", shoulder_sphere_radius, 0.0, 0.1, true, false);
  CheckRange(e, "joint_limit_stiffness", joint_limit_stiffness, 0.0, 1e6, true, false);
  CheckRange(e, "joint_limit_dissipation", joint_limit_dissipation, 0.0, 100.0, false, false);
  CheckRange(e, "joint_friction_velocity", joint_friction_velocity, 0.0, 10.0, true, false);
  CheckPositive(e, "watchdog_timeout", watchdog_timeout);
  CheckRange(e, "watchdog_damping", watchdog_damping, 0.0, 100.0, false, false);
  CheckPositive(e, "max_kp", max_kp);
  CheckPositive(e, "max_kd", max_kd);
  CheckPositive(e, "max_abs_q_des", max_abs_q_des);
  CheckPositive(e, "max_abs_qd_des", max_abs_qd_des);
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Push& p = pushes[i];
    std::ostringstream os;
    if (!std::isfinite(p.start_time) || p.start_time < 0.0) {
      os << "pushes[" << i << "].start_time must be >= 0, got " << p.start_time;
    } else if (!std::isfinite(p.duration) || p.duration <= 0.0) {
      os << "pushes[" << i << "].duration must be > 0, got " << p.duration;
    } else if (!p.force_W.allFinite()) {
      os << "pushes[" << i << "].force_W must be finite";
    }
    if (!os.str().empty()) e.push_back(os.str());
  }
  if (!(std::isfinite(platform.height) && platform.height >= 0.0 && platform.height <= 0.1)) {
    std::ostringstream os;
    os << "platform.height must be in [0, 0.1] m (0 = none), got " << platform.height;
    e.push_back(os.str());
  } else if (platform.enabled()) {
    std::ostringstream os;
    if (!std::isfinite(platform.x_min) || !std::isfinite(platform.x_max) ||
        platform.x_min >= platform.x_max) {
      os << "platform.x_min must be < platform.x_max, got " << platform.x_min << " and "
         << platform.x_max;
    } else if (platform.x_min <= kPlatformClearance && platform.x_max >= -kPlatformClearance) {
      os << "platform [" << platform.x_min << ", " << platform.x_max << "] m must keep "
         << kPlatformClearance << " m from x = 0, where the robot starts";
    }
    if (!os.str().empty()) e.push_back(os.str());
  }
  return e;
}

}  // namespace quadmpc::sim
