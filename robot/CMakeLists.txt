# The robots' low-level wire formats: the A1's legged_sdk 3.3 UDP messages, Unitree's
# low-level DDS command layout and CRC, and our joint order vs the robots' motor order.
# quadmpc_robot is plain C++17 (no DDS, no sockets), like the controller core;
# quadmpc_robot_dds converts Unitree's generated DDS types (idl/unitree/) at the border.
add_library(quadmpc_robot STATIC
  crc32.cc
  wire_status.cc
  a1_low_level.cc
  unitree_low_cmd.cc
  joint_map.cc)
target_include_directories(quadmpc_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_robot PUBLIC quadmpc_model)

if(QUADMPC_WITH_DDS)
  add_library(quadmpc_robot_dds STATIC dds/unitree_convert.cc)
  target_link_libraries(quadmpc_robot_dds PUBLIC quadmpc_robot quadmpc_unitree_idl)
endif()

# The A1's UDP transport (POSIX sockets): the bridge and the fake robot use it.
add_library(quadmpc_robot_udp STATIC udp_socket.cc)
target_include_directories(quadmpc_robot_udp PUBLIC ${PROJECT_SOURCE_DIR})
