headway_add_library(render
  SOURCES src/map_images.cpp
  DEPENDS headway::core headway::pointcloud opencv_core
  PRIVATE_DEPENDS ${HEADWAY_OPENCV_LIBS})
