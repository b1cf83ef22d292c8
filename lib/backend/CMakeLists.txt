headway_add_library(backend
  SOURCES src/optimize.cpp src/chordal.cpp src/control_fit.cpp src/se3_error.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS Ceres::ceres)
