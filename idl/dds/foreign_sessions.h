// States from a second simulator on the domain: RobotState samples whose sim_session is
// not the live one while the live one still publishes (DESIGN.md §6). The service and the
// mission runner each decide what "still publishes" means (their silences differ) and
// ignore such states; this counts them and says when to log a newly seen session.
#pragma once

#include <cstdint>

namespace quadmpc::dds {

class ForeignSessions {
 public:
  /// Counts one state of `session`; true if it differs from the last one counted (so a
  /// second simulator is logged once, not at every state).
  bool Count(std::uint32_t session) {
    ++states_;
    const bool is_new = !have_last_ || last_ != session;
    have_last_ = true;
    last_ = session;
    return is_new;
  }
  std::uint64_t states() const { return states_; }

 private:
  std::uint64_t states_ = 0;
  bool have_last_ = false;
  std::uint32_t last_ = 0;
};

}  // namespace quadmpc::dds
