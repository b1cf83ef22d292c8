headway_add_library(octree
  SOURCES src/octree_map.cpp src/voxel_accumulator.cpp src/key_box.cpp
  DEPENDS headway::core headway::pointcloud ${OCTOMAP_LIBRARIES}
  PRIVATE_DEPENDS ${HEADWAY_OPENCV_LIBS} Threads::Threads)
# OctoMap ships include directories, not imported targets with usage requirements.
target_include_directories(headway_octree SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
