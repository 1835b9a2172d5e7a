# MPC formulation benchmarks: every *_bench.cc in this folder, one binary.
file(GLOB mpc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(mpc_bench_sources)
  quadmpc_add_bench(mpc_bench SOURCES ${mpc_bench_sources} LIBS quadmpc_mpc)
endif()
