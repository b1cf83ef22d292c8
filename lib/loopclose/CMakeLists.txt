headway_add_library(loopclose
  SOURCES src/train.cpp src/detect.cpp
  DEPENDS headway::core headway::odometry headway::features)
