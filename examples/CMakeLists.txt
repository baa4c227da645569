# SPDX-License-Identifier: BSD-3-Clause
# Examples: each is a single file that shows one way to use ifs.
#   oni_odometry     the pipeline with explicit policy types over an .oni file (needs ifs::openni2)
#   custom_selector  a user's own selector, estimator, matcher and feature store over a folder
#   table1_pipelines every configuration of plans/table1-orb.json as a typed Pipeline<...>, checked
#                    against make_pipeline of the same PipelineConfig
function(ifs_add_example name)
  add_executable(ifs_example_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  set_target_properties(ifs_example_${name} PROPERTIES OUTPUT_NAME ${name}
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  target_link_libraries(ifs_example_${name} PRIVATE ${ARGN})
  ifs_target_warnings(ifs_example_${name})
endfunction()

ifs_add_example(custom_selector ifs::core ifs::opencv)
if(TARGET ifs_odometry)
  ifs_add_example(table1_pipelines ifs::odometry)
endif()
if(TARGET ifs_openni2)
  ifs_add_example(oni_odometry ifs::core ifs::opencv ifs::openni2)
endif()
