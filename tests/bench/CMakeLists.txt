# The benchmark report scripts (python3 only; no build needed).
find_program(QUADMPC_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QUADMPC_DEBIAN_PYTHON)
  add_test(NAME bench.plot_horizon
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_horizon_test.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench.plot_horizon PROPERTIES LABELS unit TIMEOUT 120)
endif()
