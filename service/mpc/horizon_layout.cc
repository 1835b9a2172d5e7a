#include "service/mpc/horizon_layout.h"

namespace quadmpc::mpc {

int FillHorizonLayout(const MpcProblem& problem, bool include_swing_legs,
                      std::vector<StepLegs>* layout) {
  const int N = problem.horizon_steps;
  if (static_cast<int>(layout->size()) < N) layout->resize(N);
  int total = 0;
  for (int i = 0; i < N; ++i) {
    StepLegs& s = (*layout)[i];
    s.count = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool stance = problem.contact(i, leg);
      if (!stance && !include_swing_legs) continue;
      s.leg[s.count] = leg;
      s.stance[s.count] = stance;
      ++s.count;
    }
    total += s.num_inputs();
  }
  return total;
}

}  // namespace quadmpc::mpc
