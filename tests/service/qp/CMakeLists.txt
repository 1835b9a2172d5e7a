# One gtest binary for the QP module: every *_test.cc in this folder.
file(GLOB qp_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(qp_test_sources)
  quadmpc_add_test(qp_test SOURCES ${qp_test_sources} LIBS quadmpc_qp quadmpc_test_support)
  target_compile_definitions(qp_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
