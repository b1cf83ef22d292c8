headway_add_library(octree
  SOURCES src/octree_map.cpp
  DEPENDS headway::core headway::io
  PRIVATE_DEPENDS ${OpenCV_LIBS} ${PCL_FILTERS_LIBRARIES} Threads::Threads)
