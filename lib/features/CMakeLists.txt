headway_add_library(features
  SOURCES src/extract.cpp src/hamming.cpp src/lift.cpp src/match.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS ${HEADWAY_OPENCV_LIBS} Threads::Threads)
