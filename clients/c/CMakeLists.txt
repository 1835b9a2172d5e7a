# quadmpc-c-client: a C client on Cyclone DDS, from the same idl/*.idl files as the
# Fast DDS side (compiled by Cyclone's idlc). Built only when Cyclone DDS is installed
# (Debian: cyclonedds-dev, cyclonedds-tools); the rest of the project does not need it.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: the C client (clients/c) is not built")
  return()
endif()

# Final types (XCDR1) are what Fast DDS 2.9 speaks: say so instead of relying on the
# default, which also silences the implicit-extensibility warning.
idlc_generate(TARGET quadmpc_cyclone_types FILES ${QUADMPC_IDL_FILES}
  INCLUDES ${PROJECT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final
  WARNINGS no-implicit-extensibility)

add_executable(quadmpc-c-client quadmpc_c_client.c)
target_link_libraries(quadmpc-c-client PRIVATE quadmpc_cyclone_types CycloneDDS::ddsc m)
set_target_properties(quadmpc-c-client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_definitions(quadmpc-c-client PRIVATE _POSIX_C_SOURCE=200809L)
