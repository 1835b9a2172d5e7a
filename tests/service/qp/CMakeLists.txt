# One gtest binary for the QP module: every *_test.cc in this folder.
file(GLOB qp_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(qp_test_sources)
  quadmpc_add_test(qp_test SOURCES ${qp_test_sources} LIBS quadmpc_qp quadmpc_test_support)
  target_compile_definitions(qp_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # qp_cli_test.cc runs the quadmpc-qp binary (service/qp/tool) on tests/data/qp.
  if(TARGET quadmpc-qp)
    find_package(nlohmann_json 3 CONFIG REQUIRED)
    add_dependencies(qp_test quadmpc-qp)
    target_link_libraries(qp_test PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(qp_test PRIVATE QUADMPC_QP_CLI="$<TARGET_FILE:quadmpc-qp>")
  endif()
endif()
