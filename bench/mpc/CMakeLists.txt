# MPC benchmarks, one binary: each backend on trot/stand problems, the formulations'
# build times, and the closed-loop horizon sweep.
quadmpc_add_bench(mpc_bench
  SOURCES convex_mpc_bench.cc formulation_build_bench.cc horizon_sweep_bench.cc
  LIBS quadmpc_mpc)
