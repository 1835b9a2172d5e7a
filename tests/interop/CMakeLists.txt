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
