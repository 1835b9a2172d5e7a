# Robot model tests: loader, leg kinematics, composite inertia. Test URDFs live in
# tests/data/model/ (never ../shared); the project model is models/a1.urdf.
find_package(urdfdom REQUIRED)   # the tests walk the URDF with urdfdom as an independent reference
quadmpc_add_test(model_test
  SOURCES
    urdf_loader_test.cc
    leg_kinematics_test.cc
    composite_inertia_test.cc
    urdf_reference.cc
  LIBS quadmpc_model quadmpc_test_support urdfdom::urdfdom_model)
target_compile_definitions(model_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
