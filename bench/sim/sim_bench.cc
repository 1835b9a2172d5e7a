// Physics cost of the Simbody A1 plant, and the lock-step loop over DDS.
//   sim_bench --benchmark_repetitions=5
// Counter "rtf" = simulated seconds per wall second (real-time factor); every benchmark
// uses real (wall) time, the CPU column shows the cost of this thread alone.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "sim/plant/a1_plant.h"
#ifdef QUADMPC_BENCH_WITH_DDS
#include "idl/dds/participant.h"
#include "sim/node/sim_node.h"
#endif

namespace quadmpc::sim {
namespace {

const JointVector kStand = JointPoseFromLeg(kStandJointPose);

PlantSettings Settings() {
  PlantSettings s;
  s.urdf_path = QUADMPC_SOURCE_DIR "/models/a1.urdf";
  return s;
}

// Stand-pose PD, or a trot-in-place: diagonal pairs lift the foot ~8 cm, 0.5 s cycle.
MotorCommand Command(double t, bool legs_move) {
  JointVector q = kStand;
  if (legs_move) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double phase = 2 * M_PI * t / 0.5 + (leg == 0 || leg == 3 ? 0.0 : M_PI);
      const double lift = std::max(0.0, std::sin(phase));
      q[3 * leg + 1] += 0.4 * lift;
      q[3 * leg + 2] -= 0.8 * lift;
    }
  }
  return PoseHoldCommand(q, 300.0, 5.0);
}

class PlantFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    plant_ = std::make_unique<A1Plant>(Settings());
    for (int i = 0; i < 250; ++i) {  // settle 0.5 s
      (void)plant_->SetCommand(Command(plant_->time(), false));
      plant_->Advance(4);
    }
  }
  void TearDown(const benchmark::State&) override { plant_.reset(); }

 protected:
  std::unique_ptr<A1Plant> plant_;
};

// One physics step (0.5 ms), standing.
BENCHMARK_DEFINE_F(PlantFixture, Step)(benchmark::State& state) {
  (void)plant_->SetCommand(Command(0, false));
  for (auto _ : state) plant_->Advance(1);
  state.counters["rtf"] = benchmark::Counter(state.iterations() * plant_->settings().step_size,
                                             benchmark::Counter::kIsRate);
}
BENCHMARK_REGISTER_F(PlantFixture, Step)->UseRealTime();

// One 2 ms control period (SetCommand + 4 steps + sample), standing.
BENCHMARK_DEFINE_F(PlantFixture, PeriodStanding)(benchmark::State& state) {
  for (auto _ : state) {
    (void)plant_->SetCommand(Command(plant_->time(), false));
    plant_->Advance(4);
  }
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() * 0.002, benchmark::Counter::kIsRate);
}
BENCHMARK_REGISTER_F(PlantFixture, PeriodStanding)->UseRealTime();

// One 2 ms control period while the legs trot in place (swing, impacts).
BENCHMARK_DEFINE_F(PlantFixture, PeriodLegsMoving)(benchmark::State& state) {
  for (auto _ : state) {
    (void)plant_->SetCommand(Command(plant_->time(), true));
    plant_->Advance(4);
  }
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() * 0.002, benchmark::Counter::kIsRate);
}
BENCHMARK_REGISTER_F(PlantFixture, PeriodLegsMoving)->UseRealTime();

// Standing period with feet-only contact (PlantSettings::body_contact = false).
static void FeetOnlyPeriodStanding(benchmark::State& state) {
  PlantSettings settings = Settings();
  settings.body_contact = false;
  A1Plant plant(settings);
  for (int i = 0; i < 250; ++i) {
    (void)plant.SetCommand(Command(plant.time(), false));
    plant.Advance(4);
  }
  for (auto _ : state) {
    (void)plant.SetCommand(Command(plant.time(), false));
    plant.Advance(4);
  }
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() * 0.002, benchmark::Counter::kIsRate);
}
BENCHMARK(FeetOnlyPeriodStanding)->UseRealTime();

#ifdef QUADMPC_BENCH_WITH_DDS
// The lock-step participant (SimNode in a thread) with a PD client in this thread, over
// the loopback profile: one iteration = state received, command sent (one 2 ms period).
class LockStepFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    std::random_device rd;
    SimConfig config;
    config.plant = Settings();
    config.status_period = 0;
    config.dds.domain = static_cast<int>(1 + rd() % 232);
    config.dds.profile = "loopback";
    client_ = std::make_unique<dds::Participant>(config.dds, "sim_bench_client");
    states_ = client_->MakeReader<msg::RobotState>();
    commands_ = client_->MakeWriter<msg::JointCommand>();
    stop_ = false;
    node_ = std::make_unique<SimNode>(config);
    thread_ = std::thread([this] { (void)node_->Run(stop_); });
  }
  void TearDown(const benchmark::State&) override {
    stop_ = true;
    thread_.join();
    node_.reset();
    client_.reset();
  }
  void RoundTrip(bool legs_move) {
    while (!states_.Take(&state_)) states_.WaitForData(std::chrono::milliseconds(100));
    const MotorCommand c = Command(state_.stamp(), legs_move);
    command_.state_seq(state_.seq());
    for (int j = 0; j < kNumJoints; ++j) {
      command_.q_des()[j] = c.q_des[j];
      command_.kp()[j] = c.kp[j];
      command_.kd()[j] = c.kd[j];
    }
    (void)commands_.Write(command_);
  }

 protected:
  std::unique_ptr<dds::Participant> client_;
  dds::Reader<msg::RobotState> states_;
  dds::Writer<msg::JointCommand> commands_;
  std::unique_ptr<SimNode> node_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  msg::RobotState state_;
  msg::JointCommand command_;
};

BENCHMARK_DEFINE_F(LockStepFixture, PeriodStanding)(benchmark::State& state) {
  for (int i = 0; i < 50; ++i) RoundTrip(false);  // discovery and settling, untimed
  for (auto _ : state) RoundTrip(false);
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() * 0.002, benchmark::Counter::kIsRate);
}
BENCHMARK_REGISTER_F(LockStepFixture, PeriodStanding)->UseRealTime();

BENCHMARK_DEFINE_F(LockStepFixture, PeriodLegsMoving)(benchmark::State& state) {
  for (int i = 0; i < 50; ++i) RoundTrip(true);
  for (auto _ : state) RoundTrip(true);
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() * 0.002, benchmark::Counter::kIsRate);
}
BENCHMARK_REGISTER_F(LockStepFixture, PeriodLegsMoving)->UseRealTime();
#endif

}  // namespace
}  // namespace quadmpc::sim
