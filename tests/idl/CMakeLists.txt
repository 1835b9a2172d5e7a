# The DDS helper (idl/dds): options, profiles, participant creation, real-time scheduling.
quadmpc_add_test(idl_test SOURCES latency_histogram_test.cc options_test.cc realtime_test.cc
  LIBS quadmpc_dds)
