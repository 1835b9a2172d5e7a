# Vendor interop: the C client on Cyclone DDS (clients/c) against Fast DDS participants,
# over real DDS on the loopback profile. Needs Cyclone DDS (the client is skipped without it).
if(NOT TARGET quadmpc-c-client)
  message(STATUS "tests/interop: no quadmpc-c-client (Cyclone DDS missing), interop tests skipped")
  return()
endif()

quadmpc_add_test(interop_cyclone_client_test SOURCES cyclone_client_test.cc
  LIBS quadmpc_dds LABELS loopback interop TIMEOUT 90)
target_compile_definitions(interop_cyclone_client_test PRIVATE
  QUADMPC_C_CLIENT="$<TARGET_FILE:quadmpc-c-client>")
add_dependencies(interop_cyclone_client_test quadmpc-c-client)

# The C client against the real simulator and the real service.
if(QUADMPC_WITH_SIM)
  quadmpc_add_test(interop_cyclone_client_sim_test SOURCES cyclone_client_sim_test.cc
    LIBS quadmpc_dds LABELS loopback interop TIMEOUT 300)
  target_include_directories(interop_cyclone_client_sim_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(interop_cyclone_client_sim_test PRIVATE
    QUADMPC_C_CLIENT="$<TARGET_FILE:quadmpc-c-client>"
    QUADMPC_SIM_BINARY="$<TARGET_FILE:quadmpc-sim>"
    QUADMPC_SERVICE_BINARY="$<TARGET_FILE:quadmpc-service>")
  add_dependencies(interop_cyclone_client_sim_test quadmpc-c-client quadmpc-sim quadmpc-service)
endif()

# Unitree's low-level DDS contract read by a client no one here wrote: a C program on
# Cyclone DDS, its LowCmd_ type made by idlc from idl/unitree/, checks every rt/lowcmd
# sample of a trot through the bridge the way unitree_sdk2 builds it (layout, CRC over
# the sample's memory, header, motor slots).
if(TARGET quadmpc-bridge AND QUADMPC_WITH_SIM)
  find_package(CycloneDDS REQUIRED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  idlc_generate(TARGET quadmpc_cyclone_unitree_types FILES ${QUADMPC_UNITREE_IDL_FILES}
    INCLUDES ${PROJECT_SOURCE_DIR}/idl/unitree
    DEFAULT_EXTENSIBILITY final
    WARNINGS no-implicit-extensibility)
  add_executable(unitree_lowcmd_check unitree_lowcmd_check.c)
  target_link_libraries(unitree_lowcmd_check PRIVATE quadmpc_cyclone_unitree_types CycloneDDS::ddsc m)
  set_target_properties(unitree_lowcmd_check PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF)
  target_compile_definitions(unitree_lowcmd_check PRIVATE _POSIX_C_SOURCE=200809L)
  add_test(NAME interop.unitree_lowcmd_contract
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/unitree_lowcmd_contract_test.py
            --build ${PROJECT_BINARY_DIR} --checker $<TARGET_FILE:unitree_lowcmd_check>
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(interop.unitree_lowcmd_contract PROPERTIES LABELS "loopback;interop" TIMEOUT 600)
endif()
