# SPDX-License-Identifier: BSD-3-Clause
# ifs::sim: the synthetic canine hallway (ifs/sim/hallway.hpp: HallwaySpec, KinectModel, GaitModel,
# the trials, and HallwayRenderer compiled here) and the GaitBlur source decorator
# (ifs/sim/gait_blur.hpp, header only). Eigen only, like ifs::core; SLAM users need not link it.
add_library(ifs_sim ${CMAKE_CURRENT_SOURCE_DIR}/hallway_renderer.cpp)
add_library(ifs::sim ALIAS ifs_sim)
set_target_properties(ifs_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME ifs_sim POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_sim PUBLIC ifs_core)
target_compile_features(ifs_sim PUBLIC cxx_std_17)
ifs_target_warnings(ifs_sim)
