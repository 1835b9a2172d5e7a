# QP solver benchmarks, one binary: the dense dual active set and the sparse solvers.
quadmpc_add_bench(qp_bench SOURCES dual_active_set_bench.cc sparse_solvers_bench.cc LIBS quadmpc_qp)
