# SPDX-License-Identifier: BSD-3-Clause
# ifs::flann: approximate descriptor matching with FLANN (no OpenCV) and FlannKdTree3, a 3D
# NeighbourIndex for the ICP estimators. FLANN stays private: the public headers include no
# FLANN header.
add_library(ifs_flann ${CMAKE_CURRENT_SOURCE_DIR}/flann_matcher.cpp ${CMAKE_CURRENT_SOURCE_DIR}/flann_kdtree.cpp)
add_library(ifs::flann ALIAS ifs_flann)
set_target_properties(ifs_flann PROPERTIES EXPORT_NAME flann OUTPUT_NAME ifs_flann
                      POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_flann PUBLIC ifs_core PRIVATE flann::flann_cpp)
target_compile_features(ifs_flann PUBLIC cxx_std_17)
ifs_target_warnings(ifs_flann)
