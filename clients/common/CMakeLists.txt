# What every client shares: names of the contract's enums.
add_library(quadmpc_client_common STATIC msg_names.cc)
target_include_directories(quadmpc_client_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_client_common PUBLIC quadmpc_idl)
