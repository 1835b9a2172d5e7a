# Clients: unit tests of the mission file/metrics and the teleop logic; loopback tests
# that run the real quadmpc-mission and quadmpc-teleop against test-side DDS peers.
quadmpc_add_test(clients_test
  SOURCES estimation_metrics_test.cc mission_file_test.cc mission_metrics_test.cc
    state_records_test.cc
    teleop_keys_test.cc
  LIBS quadmpc_mission quadmpc_teleop)
target_compile_definitions(clients_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A fake sim + service for the loopback tests of the clients.
add_executable(fake_robot fake_robot.cc)
target_link_libraries(fake_robot PRIVATE quadmpc_dds)
target_include_directories(fake_robot PRIVATE ${PROJECT_SOURCE_DIR})

find_package(nlohmann_json REQUIRED)
quadmpc_add_test(clients_loopback_test SOURCES mission_loopback_test.cc
  LIBS quadmpc_dds nlohmann_json::nlohmann_json LABELS loopback TIMEOUT 120)
target_include_directories(clients_loopback_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(clients_loopback_test PRIVATE
  QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QUADMPC_MISSION_BIN="$<TARGET_FILE:quadmpc-mission>"
  QUADMPC_FAKE_ROBOT_BIN="$<TARGET_FILE:fake_robot>")
add_dependencies(clients_loopback_test quadmpc-mission fake_robot)

quadmpc_add_test(teleop_tmux_test SOURCES teleop_tmux_test.cc
  LIBS quadmpc_dds LABELS loopback TIMEOUT 120)
target_include_directories(teleop_tmux_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(teleop_tmux_test PRIVATE
  QUADMPC_TELEOP_BIN="$<TARGET_FILE:quadmpc-teleop>")
add_dependencies(teleop_tmux_test quadmpc-teleop)

# The demo front end with the fake robot: outputs, cleanup (also on Ctrl-C), missing programs.
find_program(QUADMPC_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QUADMPC_DEBIAN_PYTHON)
  add_test(NAME demo_front_end
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.py
            ${PROJECT_BINARY_DIR} $<TARGET_FILE:fake_robot>
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(demo_front_end PROPERTIES LABELS loopback TIMEOUT 300)
  # The capability matrix's scoring (clients/demo/sweep.py) on hand-made logs.
  add_test(NAME sweep_scoring
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_scoring_test.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_scoring PROPERTIES LABELS unit TIMEOUT 60)
endif()

# ./quadmpc and demo.py find each program at its place in the build tree.
if(QUADMPC_DEBIAN_PYTHON)
  set(program_paths)
  foreach(program quadmpc-sim quadmpc-service quadmpc-mission quadmpc-teleop quadmpc-qp)
    if(TARGET ${program})
      list(APPEND program_paths ${program}=$<TARGET_FILE:${program}>)
    endif()
  endforeach()
  add_test(NAME program_paths
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/program_paths_test.py
            ${PROJECT_BINARY_DIR} ${program_paths}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(program_paths PROPERTIES LABELS unit TIMEOUT 60)
endif()
