headway_add_library(navigation
  SOURCES src/costmap.cpp src/global_planner.cpp src/local_planner.cpp src/collision.cpp
          src/closed_loop.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS Ceres::ceres ${HEADWAY_OPENCV_LIBS})
