# quadmpc-bridge: the robot bridge (issue 18). core/ is plain C++ (no DDS, no sockets):
# the safety layer and the conversions between robot messages and our plain structs.
add_library(quadmpc_bridge_core STATIC
  core/safety_settings.cc
  core/safety_layer.cc
  core/a1_conversion.cc)
target_include_directories(quadmpc_bridge_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_bridge_core PUBLIC quadmpc_robot quadmpc_model)
