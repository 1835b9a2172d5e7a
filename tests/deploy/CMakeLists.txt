# deploy/: the secure profile in the containers, tested without a container engine (the
# compose overlay's mounts, the merged configuration when docker-compose is installed, and
# the entry point's checks with stand-in programs). ./quadmpc test-containers runs the
# images themselves.
find_program(QUADMPC_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QUADMPC_DEBIAN_PYTHON)
  add_test(NAME deploy.secure_containers
    COMMAND ${QUADMPC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/secure_containers_test.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(deploy.secure_containers PROPERTIES LABELS "unit;security" TIMEOUT 120)
endif()
