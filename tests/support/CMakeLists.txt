# Test helpers shared by all test binaries.
add_library(quadmpc_test_support STATIC alloc_counter.cc)
target_include_directories(quadmpc_test_support PUBLIC ${PROJECT_SOURCE_DIR})
