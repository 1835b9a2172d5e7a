# Robot description (URDF -> RobotDescription) and leg kinematics / composite inertia.
# Plain C++ + Eigen + urdfdom; no DDS, no Simbody (the sim links this too).
find_package(urdfdom REQUIRED)   # Debian's config: targets urdfdom::urdfdom_model etc.

add_library(quadmpc_model STATIC
  urdf_loader.cc
  leg_kinematics.cc
  composite_inertia.cc)
target_include_directories(quadmpc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_model PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model)
