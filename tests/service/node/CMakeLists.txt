# The service's DDS node: message conversions.
if(TARGET quadmpc_node)
  quadmpc_add_test(node_test SOURCES message_conversion_test.cc LIBS quadmpc_node)
endif()
