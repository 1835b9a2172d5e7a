// How well the controller knows where the robot is: the state estimate it stepped on
// (ControllerStatus.estimated_*, contact_believed) against the simulator's ground truth
// (RobotState), issue 16 item 5. Plain C++ (no DDS): the runner converts each joined
// record to an EstimationSample; tests feed hand-made ones.
//
// Counted samples: the controller's own answer to the state reports standing up,
// standing or locomotion, and every estimated value is finite. Definitions (t in s):
// - heading frame: world rotated by that state's own yaw. The estimator's world frame
//   follows the IMU's drifting yaw, so each velocity is expressed in its own heading
//   frame before they are compared: e = R_z(ψ_est)ᵀ v_est − R_z(ψ_true)ᵀ v_true.
// - velocity_rms_error: sqrt(mean |e|²) over x, y and z (m/s); per axis as well.
// - height_rms_error: sqrt(mean (z_est − z_true)²) (m).
// - xy drift: the estimate is moved and turned about z so that its first counted sample
//   lies on the truth's (position and yaw); the drift is the xy distance between the two
//   at the last counted sample (m), per metre of the xy path the truth walked between
//   counted samples. Reported as 0 when that path is shorter than min_walk_for_drift_m.
// - yaw drift: (ψ_est − ψ_true) at the last counted sample minus at the first, wrapped to
//   [−180, 180) deg.
// - a restarted sim (NewSession) is a new robot: drift and yaw drift are summed over the
//   sessions, each aligned at its own start; no path or touchdown spans two sessions.
// - touchdown: a leg's contact going false → true between consecutive counted samples
//   after at least min_air_time_s without contact (a shorter break is a bounce, the same
//   stance); a sample given that does not count breaks the sequence: no touchdown across
//   it. True touchdowns come from RobotState.foot_contact, believed ones from
//   contact_believed, by the same rule.
//   Per leg in time order, a true touchdown is matched with the first unmatched believed
//   touchdown within ±contact_window_s; delay = t_believed − t_true (negative: believed
//   early). Unmatched believed touchdowns are false contacts, unmatched true ones missed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "idl/common.h"

namespace quadmpc::clients {

struct EstimationSettings {
  double contact_window_s = 0.05;  ///< s, > 0: how far a believed touchdown may be from a true one.
  double min_air_time_s = 0.02;    ///< s, >= 0: a contact back after a shorter break is a bounce.
  double min_walk_for_drift_m = 0.5;  ///< m, >= 0: shorter walks report xy_drift_per_m 0.
};

/// The trunk's motion and the feet's contact, as one side (truth or estimate) has them.
struct BaseMotion {
  std::array<double, 3> position{};               ///< m, trunk origin, world.
  std::array<double, 4> orientation{1, 0, 0, 0};  ///< quaternion w, x, y, z (R_WB).
  std::array<double, 3> velocity_world{};         ///< m/s, trunk origin, world.
  std::array<bool, 4> contact{};                  ///< per leg FR, FL, RR, RL.
};

/// One state with the controller's answer to it.
struct EstimationSample {
  double t = 0.0;       ///< s, sim time of the state.
  BaseMotion truth;     ///< RobotState.
  BaseMotion estimate;  ///< ControllerStatus.estimated_*, contact_believed.
  msg::ControllerState controller_state = msg::STATE_PASSIVE;
  msg::EstimationSource source = msg::ESTIMATION_SENSORS;
  msg::EstimatorHealth health = msg::ESTIMATOR_OFF;
  std::uint32_t estimator_resets = 0;
};

struct EstimationSummary {
  std::optional<msg::EstimationSource> source;  ///< Of the last counted sample; none: no samples.
  std::size_t samples = 0;                      ///< Counted samples.
  std::size_t nonfinite_samples = 0;  ///< Active samples skipped: an estimated value not finite.
  std::optional<double> velocity_rms_error;                      ///< m/s, |e| over x, y, z.
  std::array<std::optional<double>, 3> velocity_axis_rms_error;  ///< m/s, heading-frame x, y, z.
  std::optional<double> height_rms_error;                        ///< m.
  std::optional<double> xy_drift_m;                              ///< m, after aligning the start.
  double distance_walked_m = 0.0;                                ///< m, xy path of the truth.
  std::optional<double> xy_drift_per_m;  ///< fraction; 0 below min_walk_for_drift_m.
  std::optional<double> yaw_drift_deg;   ///< deg.
  double contact_window_ms = 0.0;        ///< ms, the matching window (±).
  double min_air_time_ms = 0.0;          ///< ms, off this long before a contact is a touchdown.
  std::size_t true_touchdowns = 0, believed_touchdowns = 0, matched_touchdowns = 0;
  std::optional<double> contact_delay_ms;  ///< Mean over matched touchdowns.
  std::optional<double> contact_delay_min_ms, contact_delay_max_ms;
  std::size_t false_contacts = 0;   ///< Believed touchdowns with no true one in the window.
  std::size_t missed_contacts = 0;  ///< True touchdowns with no believed one in the window.
  std::array<std::size_t, 4> samples_by_health{};  ///< Counted samples per EstimatorHealth.
  std::optional<msg::EstimatorHealth> health_at_end;
  std::uint32_t estimator_resets = 0;  ///< As the last counted sample reports.
};

/// The controller steps on its state in these states (counted samples).
bool EstimationCounts(msg::ControllerState state);

/// Accumulates samples in time order. Not thread-safe; allocates as touchdowns come.
class EstimationMetrics {
 public:
  /// Throws std::invalid_argument naming a setting out of range.
  explicit EstimationMetrics(const EstimationSettings& settings = {});

  /// One state with its answer; samples that do not count are skipped (see above).
  void Add(const EstimationSample& sample);
  /// A restarted sim: the samples that follow are of a new robot.
  void NewSession();
  EstimationSummary Summarize() const;

 private:
  struct Rms {
    std::size_t n = 0;
    double sum_sq = 0.0;
    void Add(double error) {
      ++n;
      sum_sq += error * error;
    }
    std::optional<double> Value() const;
  };
  void AddTouchdowns(const EstimationSample& s);
  /// Drift (m) and yaw drift (rad) of the current session; 0 before its first sample.
  double SessionXyDrift() const;
  double SessionYawDrift() const;

  EstimationSettings settings_;
  EstimationSummary summary_;
  Rms velocity_, height_;
  std::array<Rms, 3> velocity_axis_;
  /// Drift (m) and yaw drift (rad) of the sessions before this one.
  double closed_xy_drift_m_ = 0.0, closed_yaw_drift_rad_ = 0.0;
  bool have_first_ = false, have_previous_ = false;
  EstimationSample first_, previous_, last_;
  std::array<std::vector<double>, 4> true_touchdowns_, believed_touchdowns_;  ///< s, per leg.
  std::array<std::array<double, 4>, 2> off_since_{};  ///< s, [truth, estimate][leg]: contact lost.
};

/// "sensors", "ground_truth".
const char* ToString(msg::EstimationSource source);
/// "off", "converging", "ok", "diverged".
const char* ToString(msg::EstimatorHealth health);

/// The summary as the `estimation` object of the mission summary (absent values null).
nlohmann::json ToJson(const EstimationSummary& summary);

}  // namespace quadmpc::clients
