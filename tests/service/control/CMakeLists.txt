# One gtest binary for the control module: every *_test.cc in this folder.
file(GLOB control_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(control_test_sources AND TARGET quadmpc_control)
  quadmpc_add_test(control_test SOURCES ${control_test_sources}
                   LIBS quadmpc_control quadmpc_test_support TIMEOUT 300)
  target_compile_definitions(control_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
