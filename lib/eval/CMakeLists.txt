headway_add_library(eval
  SOURCES src/stats.cpp src/ate.cpp src/rpe.cpp src/drift.cpp src/relations.cpp src/plot.cpp src/report.cpp src/loops.cpp
  DEPENDS headway::core opencv_core
  PRIVATE_DEPENDS fmt::fmt ${HEADWAY_OPENCV_LIBS})
