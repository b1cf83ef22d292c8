include(GoogleTest)

# Test data: HEADWAY_DATA at run time, else ../shared/data beside the source tree.
add_library(headway_test_common STATIC common/test_helpers.cpp)
target_include_directories(headway_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(headway_test_common PUBLIC
  HEADWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(headway_test_common PUBLIC headway::core GTest::gtest PRIVATE headway_settings)

# Map checks against the simulator's true surfaces (octree tests, map benchmark).
add_library(headway_map_truth STATIC common/map_truth.cpp)
target_include_directories(headway_map_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(headway_map_truth PUBLIC headway::octree headway::sim headway::io
                      PRIVATE ${PCL_KDTREE_LIBRARIES} ${OpenCV_LIBS} headway_settings)

# Simulated recordings rendered into memory (stage tests without files).
add_library(headway_sim_frames STATIC common/sim_frames.cpp)
target_include_directories(headway_sim_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(headway_sim_frames PUBLIC headway::sim PRIVATE headway::io headway_settings)

# headway_add_test(NAME SOURCES ... DEPENDS ...)
function(headway_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE headway_test_common GTest::gtest_main headway_settings
                        ${ARG_DEPENDS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

headway_add_test(core_test
  SOURCES unit/core/pose_test.cpp unit/core/trajectory_test.cpp unit/core/frames_test.cpp
          unit/core/camera_test.cpp unit/core/pose_graph_test.cpp unit/core/association_test.cpp
          unit/core/flat_map_test.cpp unit/core/parallel_test.cpp
  DEPENDS headway::core)

headway_add_test(io_test
  SOURCES unit/io/trajectory_io_test.cpp unit/io/sequence_test.cpp unit/io/g2o_test.cpp
          unit/io/laser_io_test.cpp unit/io/map_server_test.cpp unit/io/feature_io_test.cpp
          unit/io/manifest_test.cpp unit/io/image_io_test.cpp unit/io/text_reader_test.cpp
          unit/io/atomic_file_test.cpp unit/io/survey_io_test.cpp unit/io/png_direct_test.cpp
          unit/io/pcd_direct_test.cpp
  DEPENDS headway::io ${OpenCV_LIBS} ZLIB::ZLIB PNG::PNG)
# The tokenizer's test reads the library's private header.
target_include_directories(io_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)

headway_add_test(eval_test
  SOURCES unit/eval/ate_test.cpp unit/eval/rpe_test.cpp unit/eval/drift_test.cpp
          unit/eval/relations_test.cpp unit/eval/reference_eval_test.cpp unit/eval/loops_test.cpp
  DEPENDS headway::eval headway::io)

headway_add_test(sim_test
  SOURCES unit/sim/sim_test.cpp unit/sim/map_laser_test.cpp unit/sim/floor_plan_test.cpp
  DEPENDS headway::sim headway::pipeline headway::io ${OpenCV_LIBS})

headway_add_test(features_test
  SOURCES unit/features/features_test.cpp unit/features/hamming_test.cpp
  DEPENDS headway::features headway::io ${OpenCV_LIBS})

headway_add_test(odometry_test
  SOURCES unit/odometry/odometry_test.cpp unit/odometry/color_calibration_test.cpp
  DEPENDS headway::odometry headway::features headway::eval headway::sim headway::io
          headway_sim_frames)

headway_add_test(backend_test
  SOURCES unit/backend/optimize_test.cpp
  DEPENDS headway::backend headway::io Ceres::ceres)
# The analytic SE(3) edge error is an internal of the backend, checked against Ceres's numeric
# differentiation.
target_include_directories(backend_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/backend/src)

headway_add_test(loopclose_test
  SOURCES unit/loopclose/loopclose_test.cpp
  DEPENDS headway::loopclose headway::backend headway::features headway::odometry headway::eval
          headway_sim_frames headway::io)

headway_add_test(octree_test
  SOURCES unit/octree/octree_test.cpp unit/octree/voxel_accumulator_test.cpp
          unit/octree/log_odds_map_test.cpp unit/octree/key_box_test.cpp
          unit/pointcloud/filters_test.cpp
  DEPENDS headway::octree headway_map_truth headway_sim_frames headway::io)

headway_add_test(laser_test
  SOURCES unit/laser/laser_test.cpp unit/laser/front_end_test.cpp
          unit/laser/local_trajectory_test.cpp unit/laser/loop_closure_test.cpp
          unit/laser/scan_evidence_test.cpp
  DEPENDS headway::laser)

headway_add_test(navigation_test
  SOURCES unit/navigation/navigation_test.cpp unit/navigation/collision_test.cpp
  DEPENDS headway::navigation headway::sim)

add_subdirectory(regression)
add_subdirectory(bench)

headway_add_test(survey_test
  SOURCES unit/survey/profile_test.cpp
  DEPENDS headway::survey)

# Writes sequence folders into ROS 1 bags for the import tests.
add_executable(headway_bag_fixture tools/bag_fixture.cpp)
target_link_libraries(headway_bag_fixture PRIVATE headway::rosbag1 headway::io headway_settings)
