headway_add_library(backend
  SOURCES src/optimize.cpp src/chordal.cpp src/control_fit.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS Ceres::ceres)
