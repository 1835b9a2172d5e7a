# Fault tests (label faults): bad files, and the real sim, service and mission runner
# with a hostile or broken input, each asserting the safe outcome and the counter that
# shows it.

# Bad files (tests/data/bad_files): each file-reading program refuses each one with exit
# code 2 and a message naming file, line and field; none aborts or runs on.
find_program(QUADMPC_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QUADMPC_DEBIAN_PYTHON AND TARGET quadmpc-qp)
  set(bad_files_args --data ${PROJECT_SOURCE_DIR}/tests/data/bad_files --qp $<TARGET_FILE:quadmpc-qp>)
  set(bad_files_programs quadmpc-qp)
  foreach(program service sim mission)
    if(TARGET quadmpc-${program})
      list(APPEND bad_files_args --${program} $<TARGET_FILE:quadmpc-${program}>)
      list(APPEND bad_files_programs quadmpc-${program})
    endif()
  endforeach()
  add_test(NAME faults.bad_files
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_files_test.py ${bad_files_args}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(faults.bad_files PROPERTIES LABELS "faults;unit" TIMEOUT 300)
endif()

# Corrupted states from a second writer mid-trot (needs the three programs).
if(NOT TARGET quadmpc-service OR NOT TARGET quadmpc-sim OR NOT TARGET quadmpc-mission)
  message(STATUS "fault tests skipped: need quadmpc-service, quadmpc-sim and quadmpc-mission")
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# A second RobotState writer that publishes corrupted samples under the sim's session.
add_executable(state_injector state_injector.cc)
target_link_libraries(state_injector PRIVATE quadmpc_dds)
target_include_directories(state_injector PRIVATE ${PROJECT_SOURCE_DIR})

function(quadmpc_fault_test kind)
  add_test(NAME faults.state_${kind}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.py
            --build ${PROJECT_BINARY_DIR} --kind ${kind} ${ARGN}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(faults.state_${kind} PROPERTIES LABELS "faults;loopback" TIMEOUT 300)
endfunction()

# The IMU hangs mid-trot (the sim's imu_stuck_at): detected at the border, the service damps.
add_test(NAME faults.stuck_imu
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stuck_imu_test.py --build ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(faults.stuck_imu PROPERTIES LABELS "faults;loopback" TIMEOUT 300)

foreach(kind stamp_jump seq_jump stamp_back nan_position nan_gyro nan_body_rate nan_tau
             nan_foot_force z_high z_low x_far not_unit
             sensor_stamp_jump sensor_seq_jump sensor_stamp_back sensor_nan_accel sensor_nan_gyro
             sensor_nan_q sensor_nan_tau sensor_nan_foot_force sensor_not_unit
             sensor_gyro_saturated sensor_accel_saturated sensor_joint_range)
  quadmpc_fault_test(${kind})
endforeach()

# Command authority, e-stop, lease and kill/stall/flood cases: the real sim, service and
# mission runner, with tests/faults/operator_probe as watcher and extra operator.
add_executable(operator_probe operator_probe.cc)
target_link_libraries(operator_probe PRIVATE quadmpc_dds)
target_include_directories(operator_probe PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(operator_probe quadmpc-teleop)
# estop_secure: under the secure profile, with tests/bridge's EStop publisher as a monitor.
foreach(case two_operators owner_killed mission_killed estop_behind_apply_at damp_behind_apply_at
             command_flood service_killed service_sigstop sim_restart estop_secure)
  add_test(NAME faults.authority_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/authority_test.py
            --build ${PROJECT_BINARY_DIR} --case ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(faults.authority_${case} PROPERTIES LABELS "faults;loopback" TIMEOUT 300)
endforeach()
