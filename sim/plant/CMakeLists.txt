# quadmpc_sim_plant: the A1 multibody model from the URDF (Simbody + urdfdom, no DDS).
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)

add_library(quadmpc_sim_plant STATIC a1_plant.cc plant_settings.cc plant_types.cc)
target_include_directories(quadmpc_sim_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_sim_plant
  PUBLIC Eigen3::Eigen quadmpc_model  # leg_index.h: joint order and URDF names
  PRIVATE ${Simbody_LIBRARIES} urdfdom::urdfdom_model)
# Debian's Simbody 3.7 is built without NDEBUG, and some of its header classes change
# layout with NDEBUG (SimTKcommon/internal/StateImpl.h, CacheEntryInfo's debug members):
# a Release (-DNDEBUG) translation unit that includes Simbody headers corrupts the State
# and crashes in realizeTopology(). Only a1_plant.cc includes Simbody (pimpl), so only it
# is compiled without NDEBUG.
set_source_files_properties(a1_plant.cc PROPERTIES COMPILE_OPTIONS "-UNDEBUG")
