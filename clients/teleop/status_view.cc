#include "clients/teleop/status_view.h"

#include <cstdarg>
#include <cstdio>

#include "clients/common/msg_names.h"

namespace quadmpc::clients {
namespace {

std::string Format(const char* format, ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

std::string Height(double h) { return h > 0.0 ? Format("%.3f m", h) : std::string("default"); }

}  // namespace

std::vector<std::string> KeyHelp() {
  return {
      "keys  w/s or Up/Down  forward/back      a/d  sidestep left/right",
      "      q/e or Left/Right  turn left/right   space  zero velocity",
      "      u stand up   j sit down   p passive   x damp (safe stop)",
      "      0 gait stand  1 trot  2 walk  3 pace  4 bound  5 pronk  6 gallop",
      "      +/- body height   [ ] step height   h help   Esc or Ctrl-C quit",
      "      b E-STOP (damp, latched)   r release the e-stop (then u to stand up)",
  };
}

std::vector<std::string> RenderStatus(const StatusViewInput& in) {
  std::vector<std::string> lines;
  const TeleopCommand& c = in.command;
  lines.push_back(Format("quadmpc teleop   domain %d, profile %s   h: help  Esc: quit", in.domain,
                         in.profile.c_str()));
  lines.push_back("");
  lines.push_back(
      Format("command    mode %-10s gait %-7s vx %+5.2f m/s  vy %+5.2f m/s  "
             "yaw %+5.2f rad/s",
             ToString(c.mode), ToString(c.gait), c.vx, c.vy, c.yaw_rate));
  lines.push_back(
      Format("           body height %s   step height %s   sent %zu%s%s",
             Height(c.body_height).c_str(), Height(c.step_height).c_str(), in.commands_sent,
             in.write_failures ? Format(" (%zu failed)", in.write_failures).c_str() : "",
             in.adopted ? "   (mirroring the controller until a key is pressed)" : ""));
  if (in.service_readers == 0) {
    lines.push_back(
        "           no subscriber of quadmpc/gait_command yet (is quadmpc-service "
        "running?)");
  }
  lines.push_back("");
  if (!in.status) {
    lines.push_back(
        Format("controller no ControllerStatus received yet: is quadmpc-service "
               "running on domain %d?",
               in.domain));
  } else {
    const msg::ControllerStatus& s = *in.status;
    lines.push_back(
        Format("controller state %-12s mode %-10s gait %-7s phase %.2f  "
               "stance %s%s%s%s",
               ToString(s.state()), ToString(s.mode()), ToString(s.gait()), s.phase(),
               s.stance()[0] ? "FR " : ".. ", s.stance()[1] ? "FL " : ".. ",
               s.stance()[2] ? "RR " : ".. ", s.stance()[3] ? "RL" : ".."));
    lines.push_back(
        Format("applied    vx %+5.2f m/s  vy %+5.2f m/s  yaw %+5.2f rad/s  "
               "height %.3f m%s",
               s.vx(), s.vy(), s.yaw_rate(), s.body_height(),
               s.command_clamped() ? "   [CLAMPED to limits]" : ""));
    lines.push_back(
        Format("measured   vx %+5.2f m/s  vy %+5.2f m/s  yaw %+5.2f rad/s  "
               "height %.3f m",
               s.measured_vx(), s.measured_vy(), s.measured_yaw_rate(), s.measured_height()));
    lines.push_back(Format("MPC        %-10s solve %.2f ms  %u iterations  horizon %u x %.3f s",
                           ToString(s.mpc_status()), s.mpc_solve_time() * 1e3, s.mpc_iterations(),
                           s.horizon_steps(), s.mpc_dt()));
    lines.push_back(Format("QP         %-20s IK targets out of reach %u", ToString(s.qp_status()),
                           s.ik_failures()));
    lines.push_back(
        Format("faults     %-13s rejected states %u  stale %u  clamped %u  "
               "MPC failed %u late %u",
               s.fault() == msg::FAULT_NONE ? "none" : ToString(s.fault()), s.rejected_states(),
               s.stale_state_events(), s.clamped_commands(), s.mpc_failures(), s.mpc_late()));
    lines.push_back(
        Format("authority  %s  ignored %u  lease %s%s",
               s.authority_held()
                   ? Format("%s %08x", ToString(s.authority_source()), s.authority_id()).c_str()
                   : "nobody",
               s.commands_ignored(), s.lease_expired() ? "EXPIRED (standing)" : "ok",
               s.estop_latched() ? "   E-STOP LATCHED (r releases)" : ""));
    if (in.status_age_s > kStatusStaleAfter) {
      lines.push_back(
          Format("link       STALE: last ControllerStatus %.1f s ago (service "
                 "stopped or crashed?)",
                 in.status_age_s));
    } else {
      lines.push_back(Format("link       ok, status %.2f s ago", in.status_age_s));
    }
  }
  lines.push_back("");
  if (!in.last_key.empty()) lines.push_back("last key   " + in.last_key);
  if (in.help) {
    lines.push_back("");
    for (const std::string& line : KeyHelp()) lines.push_back(line);
  }
  return lines;
}

}  // namespace quadmpc::clients
