headway_add_library(render
  SOURCES src/map_images.cpp src/profile_images.cpp
  DEPENDS headway::core headway::pointcloud headway::survey opencv_core
  PRIVATE_DEPENDS fmt::fmt ${HEADWAY_OPENCV_LIBS})
