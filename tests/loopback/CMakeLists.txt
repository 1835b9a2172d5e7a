# Cross-process DDS tests on the loopback profile.
add_executable(roundtrip_peer roundtrip_peer.cc)
target_link_libraries(roundtrip_peer PRIVATE quadmpc_dds GTest::gtest)
target_include_directories(roundtrip_peer PRIVATE ${PROJECT_SOURCE_DIR})

quadmpc_add_test(loopback_roundtrip_test SOURCES roundtrip_test.cc
  LIBS quadmpc_dds LABELS loopback TIMEOUT 60)
target_compile_definitions(loopback_roundtrip_test PRIVATE
  QUADMPC_ROUNDTRIP_PEER="$<TARGET_FILE:roundtrip_peer>")
add_dependencies(loopback_roundtrip_test roundtrip_peer)
