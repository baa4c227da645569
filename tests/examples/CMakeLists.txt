# SPDX-License-Identifier: BSD-3-Clause
# The examples run on the real data (${IFS_DATA_DIR}); a small checker verifies what they wrote.
add_executable(ifs_check_trajectory ${CMAKE_CURRENT_SOURCE_DIR}/check_trajectory.cpp)
target_link_libraries(ifs_check_trajectory PRIVATE ifs::core)
ifs_target_warnings(ifs_check_trajectory)

set(check $<TARGET_FILE:ifs_check_trajectory>)
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(seq ${IFS_DATA_DIR}/7scenes-seq)

# ATE bounds: about twice the largest ATE RMSE measured (see BENCHMARK.md, "Example tests").
set(IFS_EXAMPLE_ONI_ATE_BOUND_M 0.06)
set(IFS_EXAMPLE_CUSTOM_ATE_BOUND_M 0.08)

if(TARGET ifs_example_oni_odometry)
  set(oni $<TARGET_FILE:ifs_example_oni_odometry>)
  # (a) the real 12-frame Kinect v1 recording.
  add_test(NAME examples.oni_odometry.kinect12
           COMMAND ${oni} ${IFS_DATA_DIR}/oni/kinect-v1-12frames.oni ${out}/kinect12.tum)
  set_tests_properties(examples.oni_odometry.kinect12 PROPERTIES FIXTURES_SETUP ex_kinect12 TIMEOUT 60)
  add_test(NAME examples.oni_odometry.kinect12.check COMMAND ${check} ${out}/kinect12.tum --min-poses 2)
  set_tests_properties(examples.oni_odometry.kinect12.check PROPERTIES FIXTURES_REQUIRED ex_kinect12)

  # Bad input: exit status 1 and a message that names the file.
  add_test(NAME examples.oni_odometry.empty_recording
           COMMAND ${CMAKE_COMMAND} "-DCMD=${oni}|${IFS_DATA_DIR}/oni/header-only-0frames.oni|${out}/empty.tum"
                   -DEXIT=1 "-DMESSAGE=oni_odometry: ${IFS_DATA_DIR}/oni/header-only-0frames.oni"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  add_test(NAME examples.oni_odometry.missing_file
           COMMAND ${CMAKE_COMMAND} "-DCMD=${oni}|${out}/no-such-file.oni|${out}/missing.tum"
                   -DEXIT=1 "-DMESSAGE=oni_odometry: ${out}/no-such-file.oni"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  add_test(NAME examples.oni_odometry.usage
           COMMAND ${CMAKE_COMMAND} "-DCMD=${oni}" -DEXIT=2 "-DMESSAGE=usage:"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)

  # (b) 150 frames of 7-Scenes converted to .oni by `ifs convert`, then odometry on them.
  if(TARGET ifs_cli)
    add_test(NAME examples.oni_odometry.convert_7scenes150
             COMMAND $<TARGET_FILE:ifs_cli> convert ${seq} --last 149 ${out}/7scenes-150.oni)
    set_tests_properties(examples.oni_odometry.convert_7scenes150 PROPERTIES FIXTURES_SETUP ex_7s150_oni TIMEOUT 60)
    add_test(NAME examples.oni_odometry.7scenes150
             COMMAND ${oni} ${out}/7scenes-150.oni ${out}/7scenes-150.tum)
    set_tests_properties(examples.oni_odometry.7scenes150 PROPERTIES FIXTURES_REQUIRED ex_7s150_oni
                         FIXTURES_SETUP ex_7s150_traj TIMEOUT 60)
    add_test(NAME examples.oni_odometry.7scenes150.check
             COMMAND ${check} ${out}/7scenes-150.tum --min-poses 5 --7scenes ${seq}
                     --max-ate-m ${IFS_EXAMPLE_ONI_ATE_BOUND_M})
    set_tests_properties(examples.oni_odometry.7scenes150.check PROPERTIES FIXTURES_REQUIRED ex_7s150_traj)
  endif()
endif()

# (c) the user-defined policies on the first 200 frames of 7-Scenes.
if(TARGET ifs_example_custom_selector)
  add_test(NAME examples.custom_selector.7scenes200
           COMMAND $<TARGET_FILE:ifs_example_custom_selector> ${seq} --last 199 --out ${out}/custom-200.tum)
  set_tests_properties(examples.custom_selector.7scenes200 PROPERTIES FIXTURES_SETUP ex_custom_traj TIMEOUT 60)
  add_test(NAME examples.custom_selector.7scenes200.check
           COMMAND ${check} ${out}/custom-200.tum --min-poses 5 --7scenes ${seq}
                   --max-ate-m ${IFS_EXAMPLE_CUSTOM_ATE_BOUND_M})
  set_tests_properties(examples.custom_selector.7scenes200.check PROPERTIES FIXTURES_REQUIRED ex_custom_traj)
  add_test(NAME examples.custom_selector.missing_folder
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:ifs_example_custom_selector>|${out}/no-such-folder"
                   -DEXIT=1 "-DMESSAGE=custom_selector: ${out}/no-such-folder"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
endif()

# (d) every configuration of plans/table1-orb.json as a typed Pipeline, identical to make_pipeline's.
if(TARGET ifs_example_table1_pipelines)
  add_test(NAME examples.table1_pipelines.7scenes60
           COMMAND $<TARGET_FILE:ifs_example_table1_pipelines> ${seq} --last 59)
  set_tests_properties(examples.table1_pipelines.7scenes60 PROPERTIES TIMEOUT 900)
endif()
