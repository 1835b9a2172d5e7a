# The state estimator: sensors (IMU, encoders, foot force) -> trunk state and contacts
# (plain C++ + Eigen; no DDS).
add_library(quadmpc_estimation STATIC
  base_kalman_filter.cc
  invariant_ekf.cc
  leg_measurement.cc
  contact_estimator.cc
  state_estimator.cc)
target_include_directories(quadmpc_estimation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_estimation PUBLIC quadmpc_model Eigen3::Eigen)
