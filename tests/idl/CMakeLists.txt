# The DDS helper (idl/dds): options, profiles, participant creation, real-time scheduling.
quadmpc_add_test(idl_test SOURCES options_test.cc realtime_test.cc LIBS quadmpc_dds)
