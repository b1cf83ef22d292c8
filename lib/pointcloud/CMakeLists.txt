# PCL's point-cloud readers and writers behind a plugin loaded on first use (see pcl_ops.hpp):
# the static library headway_pointcloud holds the loader and Headway's own filters
# (filters.hpp), the module libheadway_pcl.so the PCL calls. Only pcl_common's headers (point types, PointCloud) are seen by the rest of Headway.
add_library(headway_pcl MODULE plugin/pcl_plugin.cpp)
target_include_directories(headway_pcl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(headway_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(headway_pcl PRIVATE headway_settings Eigen3::Eigen ${PCL_IO_LIBRARIES}
                      ${PCL_FILTERS_LIBRARIES})
# Beside the headway binary, where the loader looks first.
set_target_properties(headway_pcl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)

headway_add_library(pointcloud
  SOURCES src/pcl_ops.cpp src/filters.cpp src/neighbours.cpp
  DEPENDS Eigen3::Eigen Threads::Threads
  PRIVATE_DEPENDS headway::core PkgConfig::LIBLZ4)
# FLANN's k-d tree is header-only (no libflann linked; its index code calls liblz4). PCL's filters, which filters.cpp
# reproduces to the bit, were compiled without fused multiply-adds.
set_source_files_properties(src/filters.cpp src/neighbours.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(headway_pointcloud SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(headway_pointcloud PRIVATE
  HEADWAY_PCL_PLUGIN_BUILD_PATH="$<TARGET_FILE:headway_pcl>")
# Whatever links the loader gets the plugin built too.
add_dependencies(headway_pointcloud headway_pcl)
