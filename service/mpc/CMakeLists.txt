# Single-rigid-body MPC: problem, dynamics, reference, the three QP formulations and the
# ConvexMpc entry point (plain C++ + Eigen, no DDS). Every .cc here is part of the library.
file(GLOB mpc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadmpc_mpc STATIC ${mpc_sources})
target_include_directories(quadmpc_mpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_mpc PUBLIC quadmpc_qp Eigen3::Eigen)
# The sparse QP solvers and the problem-file writer may land after this module; tell
# convex_mpc.cc which are there. (A new solver source re-runs the configure through the
# QP module's CONFIGURE_DEPENDS glob, so the definitions follow the tree.)
foreach(header admm riccati_ipm ocp_to_sparse problem_io)
  if(EXISTS ${PROJECT_SOURCE_DIR}/service/qp/${header}.h)
    string(TOUPPER ${header} name)
    target_compile_definitions(quadmpc_mpc PRIVATE QUADMPC_QP_HAS_${name}=1)
  endif()
endforeach()
