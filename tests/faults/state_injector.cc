// A hostile (or broken) second writer of the state stream, for the fault tests: it reads
// the sim's samples (RobotState or SensorState, by KIND) and, once their stamp reaches T,
// publishes COUNT corrupted copies under the sim's session, each as a sample ahead of the
// one just read (seq + 200, stamp + 0.4 s: within the service's bounds on a step, and
// still new to the service when this process lags the stream by up to 0.4 s). Then it
// keeps quiet until killed.
//
//   state_injector DOMAIN KIND T [COUNT]
//
// RobotState kinds (the ground-truth source): stamp_jump (+1000 s), seq_jump (2^64 - 11),
// stamp_back (-1 s), nan_position, nan_gyro, nan_body_rate, nan_tau, nan_foot_force,
// z_high (100 m), z_low (-5 m), x_far (1e12 m), not_unit (quaternion x 2).
// SensorState kinds (the sensor source, prefixed "sensor_"): sensor_stamp_jump,
// sensor_seq_jump, sensor_stamp_back, sensor_nan_accel, sensor_nan_gyro, sensor_nan_q,
// sensor_nan_tau, sensor_nan_foot_force, sensor_not_unit, sensor_gyro_saturated (100 rad/s),
// sensor_accel_saturated (1000 m/s²), sensor_joint_range (q 10 rad).
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>

#include "idl/dds/participant.h"

namespace {
namespace msg = quadmpc::msg;
std::atomic<bool> g_stop{false};
constexpr unsigned long long kAhead = 200;  // samples
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
void OnSignal(int) { g_stop = true; }

/// The ordering faults, shared by both message types.
template <class State>
bool CorruptOrder(const std::string& kind, State* s) {
  if (kind == "stamp_jump")
    s->stamp(s->stamp() + 1000.0);
  else if (kind == "seq_jump")
    s->seq(std::numeric_limits<unsigned long long>::max() - 10);
  else if (kind == "stamp_back")
    s->stamp(s->stamp() - 1.0);
  else
    return false;
  return true;
}

bool Corrupt(const std::string& kind, msg::RobotState* s) {
  if (CorruptOrder(kind, s)) return true;
  if (kind == "nan_position")
    s->position()[2] = kNan;
  else if (kind == "nan_gyro")
    s->imu_gyro()[0] = kNan;
  else if (kind == "nan_body_rate")
    s->angular_velocity_body()[1] = kNan;
  else if (kind == "nan_tau")
    s->tau()[4] = kNan;
  else if (kind == "nan_foot_force")
    s->foot_normal_force()[2] = kNan;
  else if (kind == "z_high")
    s->position()[2] = 100.0;
  else if (kind == "z_low")
    s->position()[2] = -5.0;
  else if (kind == "x_far")
    s->position()[0] = 1e12;
  else if (kind == "not_unit")
    for (double& v : s->orientation()) v *= 2.0;
  else
    return false;
  return true;
}

bool Corrupt(const std::string& kind, msg::SensorState* s) {
  if (CorruptOrder(kind, s)) return true;
  if (kind == "nan_accel")
    s->imu_accel()[2] = kNan;
  else if (kind == "nan_gyro")
    s->imu_gyro()[0] = kNan;
  else if (kind == "nan_q")
    s->q()[7] = kNan;
  else if (kind == "nan_tau")
    s->tau_est()[4] = kNan;
  else if (kind == "nan_foot_force")
    s->foot_force_raw()[2] = kNan;
  else if (kind == "not_unit")
    for (double& v : s->imu_orientation()) v *= 2.0;
  else if (kind == "gyro_saturated")
    s->imu_gyro()[1] = 100.0;
  else if (kind == "accel_saturated")
    s->imu_accel()[0] = 1000.0;
  else if (kind == "joint_range")
    s->q()[2] = 10.0;
  else
    return false;
  return true;
}

template <class State>
int Inject(const quadmpc::dds::DdsOptions& options, const std::string& kind, double at, int count) {
  State probe;
  if (!Corrupt(kind, &probe)) {
    std::fprintf(stderr, "state_injector: unknown kind '%s'\n", kind.c_str());
    return 2;
  }
  quadmpc::dds::Participant participant(options, "state_injector");
  // The writer first, matched with the service's reader (and the runner's, for
  // RobotState) before the sim, which waits for our reader, starts.
  auto writer = participant.MakeWriter<State>();
  constexpr bool kSensor = std::is_same_v<State, msg::SensorState>;
  if (!writer.WaitForMatch(std::chrono::seconds(30), kSensor ? 1 : 2)) {
    std::fprintf(stderr, "state_injector: the state readers not matched\n");
    return 1;
  }
  auto reader = participant.MakeReader<State>();
  State state;
  int sent = 0;
  bool seen = false;
  while (!g_stop) {
    if (!reader.WaitForData(std::chrono::milliseconds(100)) || !reader.TakeLatest(&state)) continue;
    if (!seen) {
      seen = true;
      std::printf("state_injector: first state seq %llu (t=%.3f); %d readers of ours matched\n",
                  static_cast<unsigned long long>(state.seq()), state.stamp(), writer.matched());
      std::fflush(stdout);
    }
    if (sent >= count || state.stamp() < at) continue;
    State bad = state;
    bad.seq(state.seq() + kAhead);
    bad.stamp(state.stamp() + 0.002 * kAhead);
    (void)Corrupt(kind, &bad);
    if (writer.Write(bad)) ++sent;
    std::printf("state_injector: %s after seq %llu (t=%.3f), %d readers matched: sent %d of %d\n",
                kind.c_str(), static_cast<unsigned long long>(state.seq()), state.stamp(),
                writer.matched(), sent, count);
    std::fflush(stdout);
  }
  return sent == count ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: state_injector DOMAIN KIND T [COUNT]\n");
    return 2;
  }
  const std::string kind = argv[2];
  const double at = std::atof(argv[3]);
  const int count = argc > 4 ? std::atoi(argv[4]) : 1;
  signal(SIGTERM, OnSignal);
  signal(SIGINT, OnSignal);
  quadmpc::dds::DdsOptions options;
  options.domain = std::atoi(argv[1]);
  options.profile = "loopback";
  const std::string sensor_prefix = "sensor_";
  if (kind.rfind(sensor_prefix, 0) == 0) {
    return Inject<msg::SensorState>(options, kind.substr(sensor_prefix.size()), at, count);
  }
  return Inject<msg::RobotState>(options, kind, at, count);
}
