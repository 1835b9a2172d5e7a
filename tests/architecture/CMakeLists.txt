# The core (service/ minus node/) must never include DDS or Simbody headers.
add_test(NAME architecture.core_has_no_dds_or_simbody
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.cmake)
set_tests_properties(architecture.core_has_no_dds_or_simbody PROPERTIES LABELS unit)
