# One gtest binary for the MPC module: every *_test.cc in this folder.
file(GLOB mpc_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
quadmpc_add_test(mpc_test SOURCES ${mpc_test_sources} LIBS quadmpc_mpc quadmpc_test_support)
# GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen's
# dynamic-size GEMM kernels are instantiated with -march=native (a known false positive);
# the test's dense reference computations trigger it.
target_compile_options(mpc_test PRIVATE -Wno-maybe-uninitialized)
