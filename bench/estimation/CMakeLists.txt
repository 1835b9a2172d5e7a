# State estimator benchmarks: one StateEstimator::Step() per filter (kf, bias_kf, inekf).
quadmpc_add_bench(estimation_bench SOURCES estimation_bench.cc LIBS quadmpc_estimation)
target_compile_definitions(estimation_bench PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
