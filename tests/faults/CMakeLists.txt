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
