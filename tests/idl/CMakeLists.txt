# The DDS helper (idl/dds): options, profiles, participant creation.
quadmpc_add_test(idl_test SOURCES options_test.cc LIBS quadmpc_dds)
