// What a mission run is judged by: the summary of issue 6, computed from the samples the
// mission runner receives. Plain C++ (no DDS): the runner converts messages to the
// structs below; tests feed hand-made samples.
//
// Definitions (sim time t in s; heights in m; angles from the trunk quaternion, Z-Y-X):
// - active: the commanded mode is stand or locomotion and the robot has stood up since
//   that mode was commanded (controller reports standing/locomotion, or the body height
//   reached stood_up_fraction x target). Leaving stand/locomotion clears "stood up".
// - fell: while active, height < fall_height or |roll| or |pitch| > fall_tilt_deg.
// - settled: at least settling_time after the latest command change (or after standing up).
// - vx/vy/yaw_rate RMS errors: measured (heading frame: world rotated by the trunk's yaw;
//   yaw rate about world z) minus commanded, over samples that are active, settled and
//   in locomotion. height RMS error: over active and settled samples, against the
//   controller's applied body height when reported, else the commanded, else
//   default_height. max roll/pitch: over active samples.
// - distance: horizontal path length of the trunk origin over the whole run.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/mission/mission_file.h"
#include "idl/common.h"

namespace quadmpc::clients {

struct MetricsSettings {
  double settling_time = 1.0;      ///< s after a command change excluded from RMS errors.
  double fall_height = 0.15;       ///< m; below it (while active) the robot fell.
  double fall_tilt_deg = 35.0;     ///< deg; |roll| or |pitch| above it (while active): fell.
  double default_height = 0.28;    ///< m; target height when neither command nor status has one.
  double stood_up_fraction = 0.9;  ///< Stood up once height >= this x target height.
  double stand_up_timeout = 5.0;   ///< s; stand commanded this long without standing up: failed.
};

/// The trunk's motion in one RobotState.
struct StateSample {
  double t = 0.0;                                 ///< s, sim time.
  std::array<double, 3> position{};               ///< m, world.
  std::array<double, 4> orientation{1, 0, 0, 0};  ///< quaternion w, x, y, z (R_WB).
  std::array<double, 3> velocity_world{};         ///< m/s, world.
  double yaw_rate = 0.0;                          ///< rad/s, angular velocity about world z.
};

/// What the controller last reported (from ControllerStatus), if anything.
struct ControllerSnapshot {
  msg::ControllerState state = msg::STATE_PASSIVE;
  double body_height = 0.0;  ///< m, applied; 0 = not reported.
};

/// Roll, pitch, yaw (rad, Z-Y-X) of a unit quaternion w, x, y, z.
std::array<double, 3> RollPitchYaw(const std::array<double, 4>& q);

/// Velocity `v_W` (world) in the heading frame of orientation `q_WB` (w, x, y, z): world
/// rotated by the trunk's yaw, R_z(ψ)ᵀ v_W (z unchanged).
std::array<double, 3> InHeadingFrame(const std::array<double, 4>& q_WB,
                                     const std::array<double, 3>& v_W);

/// Linear-interpolated percentile p in [0, 100] of `values` (sorted copy); nullopt if empty.
std::optional<double> Percentile(std::vector<double> values, double p);

/// p50, p99 and max of a set of values (empty: count 0, no values).
struct Distribution {
  std::size_t count = 0;
  std::optional<double> p50, p99, max;
};
Distribution DistributionOf(const std::vector<double>& values);

/// Tracking over one command's span.
struct SegmentSummary {
  MissionCommand command;             ///< As commanded.
  double t_start = 0.0, t_end = 0.0;  ///< s, first and last sample under this command.
  std::size_t settled_samples = 0;    ///< Active, settled samples.
  std::optional<double> mean_vx, mean_vy, mean_yaw_rate, mean_height;    ///< Over those.
  std::optional<double> vx_rms_error, vy_rms_error, yaw_rate_rms_error;  ///< Locomotion only.
};

struct MissionSummary {
  bool fell = false;
  std::optional<double> fell_at;  ///< s, first fall detected.
  std::string fall_reason;        ///< e.g. "height 0.12 m < 0.15 m".
  bool stood_up = false;          ///< Stood up at least once.
  bool stand_up_failed = false;   ///< Stand commanded > stand_up_timeout without standing.
  double duration_s = 0.0;        ///< s of sim time covered by the samples.
  double distance_m = 0.0;        ///< Horizontal path length.
  double displacement_m = 0.0;    ///< Horizontal distance first to last position.
  std::optional<double> vx_rms_error, vy_rms_error, yaw_rate_rms_error, height_rms_error;
  double max_roll_deg = 0.0, max_pitch_deg = 0.0;
  Distribution mpc_solve_ms;
  Distribution control_latency_ms;
  std::size_t samples = 0;
  std::vector<SegmentSummary> segments;
};

/// Accumulates samples in time order. Not thread-safe; allocates as samples grow.
class MissionMetrics {
 public:
  explicit MissionMetrics(const MetricsSettings& settings = {});

  /// One state under `command` (nullptr before the first command) with the controller's
  /// latest report (nullptr when none).
  void AddState(const StateSample& sample, const MissionCommand* command,
                const ControllerSnapshot* status);
  /// One distinct MPC solve, ms.
  void AddSolveTime(double ms) { solve_ms_.push_back(ms); }
  /// One control latency (RobotState k received -> JointCommand k received), ms.
  void AddLatency(double ms) { latency_ms_.push_back(ms); }

  /// The target body height (m) for a command and status, as the metrics use it.
  double TargetHeight(const MissionCommand* command, const ControllerSnapshot* status) const;
  bool active() const { return active_; }
  bool fell() const { return summary_.fell; }

  MissionSummary Summarize() const;

 private:
  struct Accumulator {
    std::size_t n = 0;
    double sum = 0.0, sum_sq = 0.0;
    void Add(double value, double error) {
      ++n;
      sum += value;
      sum_sq += error * error;
    }
    std::optional<double> Mean() const { return n ? std::optional<double>(sum / n) : std::nullopt; }
    std::optional<double> Rms() const {
      return n ? std::optional<double>(std::sqrt(sum_sq / n)) : std::nullopt;
    }
  };
  struct Segment {
    SegmentSummary summary;
    Accumulator vx, vy, yaw_rate, height;
  };

  MetricsSettings settings_;
  MissionSummary summary_;
  std::vector<Segment> segments_;
  Accumulator vx_, vy_, yaw_rate_, height_;
  std::vector<double> solve_ms_, latency_ms_;
  bool have_first_ = false;
  double first_t_ = 0.0, last_t_ = 0.0;
  std::array<double, 2> first_xy_{}, last_xy_{};
  int command_line_ = -1;       // line of the command in effect (identifies it)
  double change_t_ = 0.0;       // s, latest command change or stand-up
  bool upright_mode_ = false;   // commanded stand or locomotion
  double upright_since_ = 0.0;  // s, since when
  bool stood_up_ = false;
  bool active_ = false;
};

/// The summary as the JSON object of issue 6 (absent statistics are null).
nlohmann::json ToJson(const MissionSummary& summary);

}  // namespace quadmpc::clients
