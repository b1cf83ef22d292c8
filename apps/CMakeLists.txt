add_executable(headway main.cpp commands/evaluate.cpp commands/simulate.cpp commands/extract.cpp
  commands/match.cpp commands/odometry.cpp commands/optimize.cpp commands/pose.cpp)
target_include_directories(headway PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(headway PRIVATE headway::io headway::eval headway::sim headway::features headway::odometry headway::backend CLI11::CLI11 headway_settings)
