# SPDX-License-Identifier: BSD-3-Clause
# ifs::ceres: pose-graph optimisation (ifs/ceres/pose_graph_optimizer.hpp: optimize_pose_graph).
# Ceres stays private: the public header includes no Ceres header (a static ifs_ceres still
# needs Ceres at link time, which ifsConfig.cmake finds).
add_library(ifs_ceres ${CMAKE_CURRENT_SOURCE_DIR}/pose_graph_optimizer.cpp)
add_library(ifs::ceres ALIAS ifs_ceres)
set_target_properties(ifs_ceres PROPERTIES EXPORT_NAME ceres OUTPUT_NAME ifs_ceres POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_ceres PUBLIC ifs_core PRIVATE Ceres::ceres)
target_compile_features(ifs_ceres PUBLIC cxx_std_17)
ifs_target_warnings(ifs_ceres)
