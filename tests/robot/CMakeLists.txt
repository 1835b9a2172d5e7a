# Byte-level tests of the robots' wire formats (robot/), and Unitree's DDS types over
# real DDS (label loopback).
quadmpc_add_test(robot_test
  SOURCES crc32_test.cc a1_low_level_test.cc unitree_low_cmd_test.cc joint_map_test.cc
  LIBS quadmpc_robot quadmpc_test_support)
if(QUADMPC_WITH_DDS)
  quadmpc_add_test(robot_unitree_dds_test SOURCES unitree_dds_test.cc
    LIBS quadmpc_robot_dds quadmpc_dds LABELS loopback TIMEOUT 60)
endif()
# The A1's UDP transport on loopback (robot/udp_socket.h).
quadmpc_add_test(robot_udp_test SOURCES udp_socket_test.cc LIBS quadmpc_robot_udp LABELS loopback)
