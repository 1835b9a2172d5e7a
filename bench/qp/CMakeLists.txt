# QP solver benchmarks: every *_bench.cc in this folder, one binary.
file(GLOB qp_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(qp_bench_sources)
  quadmpc_add_bench(qp_bench SOURCES ${qp_bench_sources} LIBS quadmpc_qp)
endif()
