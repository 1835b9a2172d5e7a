# One gtest binary for the MPC module: every *_test.cc in this folder.
file(GLOB mpc_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
quadmpc_add_test(mpc_test SOURCES ${mpc_test_sources} LIBS quadmpc_mpc quadmpc_test_support)
