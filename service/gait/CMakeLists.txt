# Gait schedule, footholds and swing trajectories (plain C++ + Eigen). Every .cc in this
# folder is part of the library.
file(GLOB gait_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadmpc_gait STATIC ${gait_sources})
target_include_directories(quadmpc_gait PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_gait PUBLIC Eigen3::Eigen)
