# Google Benchmark programs. Run: ./quadmpc bench (JSON reports go to out/bench/).
find_package(benchmark REQUIRED)

# quadmpc_add_bench(<name> SOURCES <files...> LIBS <targets...>)
function(quadmpc_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  set_property(GLOBAL APPEND PROPERTY QUADMPC_BENCHES ${name})
endfunction()

add_subdirectory(estimation)  # estimation_bench; accuracy.py is the closed-loop measurement
add_subdirectory(model)
add_subdirectory(mpc)
add_subdirectory(qp)
add_subdirectory(sim)

# Every benchmark program (./quadmpc bench builds this target).
get_property(benches GLOBAL PROPERTY QUADMPC_BENCHES)
add_custom_target(quadmpc-benches)
add_dependencies(quadmpc-benches ${benches})
