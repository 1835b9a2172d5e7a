# Gait schedule, footholds and swing trajectories (plain C++ + Eigen).
add_library(quadmpc_gait STATIC
  foothold_planner.cc
  gait_pattern.cc
  gait_scheduler.cc
  swing_trajectory.cc)
target_include_directories(quadmpc_gait PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_gait PUBLIC Eigen3::Eigen)
