# The controller. Core modules (plain C++ + Eigen, no DDS) first, then the DDS node.
add_subdirectory(model)    # URDF -> robot description, leg kinematics
add_subdirectory(qp)       # QP problem types and solvers
add_subdirectory(mpc)      # single-rigid-body MPC formulations
add_subdirectory(gait)     # gait schedule, footholds, swing legs
add_subdirectory(estimation) # state estimator: sensors -> trunk state, contacts
add_subdirectory(control)  # locomotion controller, state machine, safety
if(QUADMPC_WITH_DDS)
  add_subdirectory(node)   # the DDS adapter and quadmpc-service
endif()
