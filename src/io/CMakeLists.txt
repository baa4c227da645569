# SPDX-License-Identifier: BSD-3-Clause
# ifs::io: the run folder `ifs run` writes (RunRecord: write_run_record, read_run_record).
# nlohmann_json stays private and is header only: the public headers include no JSON header
# and an installed static ifs_io needs nothing of it at link time.
file(GLOB IFS_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ifs_io ${IFS_IO_SOURCES})
add_library(ifs::io ALIAS ifs_io)
set_target_properties(ifs_io PROPERTIES EXPORT_NAME io OUTPUT_NAME ifs_io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_io PUBLIC ifs_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_features(ifs_io PUBLIC cxx_std_17)
ifs_target_warnings(ifs_io)
