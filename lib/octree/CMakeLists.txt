headway_add_library(octree
  SOURCES src/octree_map.cpp
  DEPENDS headway::core headway::io
  PRIVATE_DEPENDS ${HEADWAY_OPENCV_LIBS} Threads::Threads)
