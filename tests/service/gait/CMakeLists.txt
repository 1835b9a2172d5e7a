# One gtest binary for the gait module: every *_test.cc in this folder.
file(GLOB gait_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(gait_test_sources)
  quadmpc_add_test(gait_test SOURCES ${gait_test_sources} LIBS quadmpc_gait quadmpc_test_support)
endif()
