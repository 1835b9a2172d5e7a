# Google Benchmark programs. Run: ./quadmpc bench (JSON reports go to out/bench/).
find_package(benchmark REQUIRED)

# quadmpc_add_bench(<name> SOURCES <files...> LIBS <targets...>)
function(quadmpc_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  set_property(GLOBAL APPEND PROPERTY QUADMPC_BENCHES ${name})
endfunction()

file(GLOB bench_modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${bench_modules})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every benchmark program (./quadmpc bench builds this target).
get_property(benches GLOBAL PROPERTY QUADMPC_BENCHES)
add_custom_target(quadmpc-benches)
add_dependencies(quadmpc-benches ${benches})
