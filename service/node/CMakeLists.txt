# The DDS adapter around the controller core, and the quadmpc-service program.
if(NOT TARGET quadmpc_control)
  message(STATUS "quadmpc-service skipped: needs quadmpc_control")
  return()
endif()
find_package(CLI11 REQUIRED)

add_library(quadmpc_node STATIC answer_timing.cc command_queue.cc message_conversion.cc service_node.cc
            service_commands.cc)
target_include_directories(quadmpc_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_node PUBLIC quadmpc_control quadmpc_dds)

add_executable(quadmpc-service main.cc)
target_link_libraries(quadmpc-service PRIVATE quadmpc_node CLI11::CLI11)
target_compile_definitions(quadmpc-service PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
