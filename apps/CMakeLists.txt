add_executable(headway main.cpp heap.cpp commands/evaluate.cpp commands/simulate.cpp commands/import.cpp commands/extract.cpp
  commands/match.cpp commands/odometry.cpp commands/optimize.cpp commands/pose.cpp commands/loopclose.cpp
  commands/octree.cpp commands/profile.cpp commands/export.cpp commands/grid.cpp commands/costmap.cpp commands/plan.cpp commands/run.cpp)
target_include_directories(headway PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The shipped vocabulary, found from the build tree.
target_compile_definitions(headway PRIVATE HEADWAY_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
target_link_libraries(headway PRIVATE headway::io headway::eval headway::sim headway::pipeline headway::features headway::odometry headway::backend headway::loopclose headway::octree headway::render headway::laser headway::navigation headway::survey CLI11::CLI11 fmt::fmt headway_settings)
