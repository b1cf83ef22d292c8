# The pipeline: what the stages read and write in a sequence folder or workspace (apps ->
# pipeline -> stages -> io/core).
headway_add_library(pipeline
  SOURCES src/simulate.cpp src/frontend.cpp src/maps.cpp src/backend.cpp src/navigation.cpp src/laser.cpp src/evaluation.cpp src/run.cpp src/report.cpp src/survey.cpp src/import.cpp
  DEPENDS headway::core headway::io headway::sim headway::features headway::odometry
          headway::loopclose headway::octree headway::render
          headway::backend headway::navigation headway::laser
          headway::eval headway::survey headway::rosbag1
  PRIVATE_DEPENDS headway::pointcloud fmt::fmt nlohmann_json::nlohmann_json)
