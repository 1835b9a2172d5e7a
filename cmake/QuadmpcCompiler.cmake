# Compiler settings shared by every target: warnings, -march=native, ccache.
add_compile_options(-Wall -Wextra -Werror=unused-result)

if(QUADMPC_NATIVE)
  add_compile_options(-march=native)
endif()

# ccache: CCACHE_BASEDIR makes the hashes relative to the source root, so a fresh clone
# in another folder (as CI makes) hits the cache.
find_program(QUADMPC_CCACHE ccache)
if(QUADMPC_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${QUADMPC_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_C_COMPILER_LAUNCHER})
endif()

