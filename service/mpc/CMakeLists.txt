# Single-rigid-body MPC: problem, dynamics, reference, the three QP formulations and the
# ConvexMpc entry point (plain C++ + Eigen, no DDS). Every .cc here is part of the library.
file(GLOB mpc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadmpc_mpc STATIC ${mpc_sources})
target_include_directories(quadmpc_mpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_mpc PUBLIC quadmpc_qp Eigen3::Eigen)
