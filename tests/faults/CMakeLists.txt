# Fault tests (label faults): the real sim, service and mission runner with a hostile or
# broken input, each asserting the safe outcome and the counter that shows it.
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

foreach(kind stamp_jump seq_jump stamp_back nan_position nan_gyro nan_body_rate nan_tau
             nan_foot_force z_high z_low x_far not_unit)
  quadmpc_fault_test(${kind})
endforeach()
