# The locomotion controller: settings, state machine, MPC scheduling, leg control, the
# border checks and command authority (plain C++ + Eigen + yaml-cpp; no DDS).
find_package(yaml-cpp REQUIRED)
add_library(quadmpc_control STATIC
  balance_force_solver.cc   # the MPC's stand-in and fallback
  command.cc                # operator command, clamping to the limits
  command_authority.cc      # which operator commands
  contact_prior.cc
  controller_settings.cc
  estop_latch.cc
  force_plan.cc
  leg_control.cc            # leg kinematics and per-leg joint commands
  locomotion_controller.cc  # command shaping, MPC scheduling, the modes' commands
  mode_machine.cc           # the modes and the rules between them
  mpc_force_solver.cc       # the ConvexMpc behind the ForceSolver seam
  plan_exchange.cc
  robot_state.cc
  settings_yaml.cc
  state_gate.cc             # the border: every state sample checked
  stop_ramp.cc)             # the dead-man's slow-down to a stand
target_include_directories(quadmpc_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_control PUBLIC quadmpc_estimation quadmpc_gait quadmpc_model quadmpc_mpc Eigen3::Eigen
                      PRIVATE yaml-cpp)
