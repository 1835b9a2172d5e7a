# Keyboard teleop: key logic and screen (plain C++, unit-tested), terminal, DDS main.
find_package(CLI11 REQUIRED)

add_library(quadmpc_teleop STATIC teleop_keys.cc status_view.cc terminal.cc)
target_include_directories(quadmpc_teleop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_teleop PUBLIC quadmpc_client_common)

add_executable(quadmpc-teleop main.cc)
target_link_libraries(quadmpc-teleop PRIVATE quadmpc_teleop quadmpc_dds CLI11::CLI11)
