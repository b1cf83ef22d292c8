headway_add_library(sim
  SOURCES src/options.cpp src/motion.cpp src/scene.cpp src/roadway_scene.cpp src/texture.cpp
          src/render.cpp src/visibility.cpp src/simulate.cpp src/map_laser.cpp src/floor_plan.cpp
          src/navigation_scenario.cpp
  DEPENDS headway::core opencv_core
  PRIVATE_DEPENDS fmt::fmt ${HEADWAY_OPENCV_LIBS} Threads::Threads)
