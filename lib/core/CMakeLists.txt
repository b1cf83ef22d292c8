headway_add_library(core
  SOURCES src/pose.cpp src/trajectory.cpp src/camera.cpp src/frames.cpp src/pose_graph.cpp
          src/scan.cpp src/association.cpp src/roadway.cpp src/vocabulary.cpp src/error.cpp src/rgbd_frames.cpp
          src/plugin.cpp
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS ${CMAKE_DL_LIBS})
