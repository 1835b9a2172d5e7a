// Force-included (-include) into every C++ translation unit that uses Eigen, with GCC 12
// only (see the top-level CMakeLists.txt, next to find_package(Eigen3)).
//
// Under -march=native on an AVX-512 machine, Eigen's packet math inlines the x86
// intrinsics everywhere, and GCC 12 warns inside them about code that is fine:
// - GCC bug 105593 (fixed in 12.3; Debian 12 has 12.2): the intrinsics make their
//   "don't care" operands with a self-initialised variable (`__m512d __Y = __Y;` in
//   _mm512_undefined_pd() and its siblings), and every inlined use is reported as
//   -Wmaybe-uninitialized: about 1,600 warnings in one build.
// - GCC bug 106247 (Eigen issue 2506): a 512-bit load in a branch that a small
//   fixed-size source (e.g. `VectorXd v; v = Vector2d(...)`) never takes is reported as
//   -Warray-bounds.
//
// GCC looks up a warning's pragma state at the innermost inlined location, which is in
// the intrinsics headers. Including them here first, once, with these warnings off
// silences exactly those headers; the project's own code keeps every warning.
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
