# Robot model benchmarks: leg FK + Jacobian, IK, composite inertia (A1, models/a1.urdf).
quadmpc_add_bench(model_bench SOURCES model_bench.cc LIBS quadmpc_model)
target_compile_definitions(model_bench PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
