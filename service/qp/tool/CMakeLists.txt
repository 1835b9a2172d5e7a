# quadmpc-qp: solve QP problem directories (OSQP-form Matrix Market files) with any
# registered solver. Installed with the project (install rules are added with packaging).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
add_executable(quadmpc-qp quadmpc_qp_main.cc)
target_link_libraries(quadmpc-qp PRIVATE quadmpc_qp CLI11::CLI11 nlohmann_json::nlohmann_json)
