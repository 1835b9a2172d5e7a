# DDS Security (the secure profile): identities, grants and encryption with material that
# `./quadmpc secure init` (deploy/secure-init.sh) makes in a temporary directory.
quadmpc_add_test(security_test SOURCES security_test.cc wire_capture.cc
  LIBS quadmpc_dds LABELS "security;loopback;faults" TIMEOUT 180)
target_include_directories(security_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(security_test PRIVATE
  QUADMPC_SECURE_INIT="${PROJECT_SOURCE_DIR}/deploy/secure-init.sh")
