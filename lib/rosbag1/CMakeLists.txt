# ROS 1 bags through Debian's librosbag-storage and message packages (scripts/setup.sh installs
# them), in a module loaded on first use (src/bag_loader.cpp): the static library
# headway_rosbag1 holds the loader, libheadway_rosbag.so the ROS calls. The packages nest their
# headers one folder deeper than the includes expect.
set(HEADWAY_ROSBAG_LIBS rosbag_storage rostime cpp_common roscpp_serialization console_bridge
    class_loader boost_filesystem)
set(HEADWAY_ROSBAG_LINK "")
foreach(lib ${HEADWAY_ROSBAG_LIBS})
  find_library(HEADWAY_LIB_${lib} ${lib} REQUIRED)
  list(APPEND HEADWAY_ROSBAG_LINK ${HEADWAY_LIB_${lib}})
endforeach()
find_path(HEADWAY_ROSBAG_INCLUDE rosbag/bag.h REQUIRED)
set(HEADWAY_ROSBAG_NESTED "")
foreach(pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(HEADWAY_NESTED_${pkg} ${pkg} PATHS /usr/include/${pkg} NO_DEFAULT_PATH REQUIRED)
  list(APPEND HEADWAY_ROSBAG_NESTED /usr/include/${pkg})
endforeach()

# The module: its own builds of core's error.cpp and pose.cpp (io::DataError, core::Pose3: the
# static libraries are not built position-independent), headers of core and io, nothing else
# of Headway. Every symbol must resolve at link time.
add_library(headway_rosbag MODULE plugin/bag_reader.cpp plugin/bag_sink.cpp
            ${PROJECT_SOURCE_DIR}/lib/core/src/error.cpp ${PROJECT_SOURCE_DIR}/lib/core/src/pose.cpp)
target_include_directories(headway_rosbag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/lib/core/include ${PROJECT_SOURCE_DIR}/lib/io/include)
target_include_directories(headway_rosbag SYSTEM PRIVATE ${HEADWAY_ROSBAG_INCLUDE}
                           ${HEADWAY_ROSBAG_NESTED})
target_link_libraries(headway_rosbag PRIVATE headway_settings Eigen3::Eigen ${HEADWAY_ROSBAG_LINK})
target_link_options(headway_rosbag PRIVATE -Wl,--no-undefined)
# Beside the headway binary, where the loader looks first.
set_target_properties(headway_rosbag PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)

headway_add_library(rosbag1
  SOURCES src/bag_loader.cpp
  DEPENDS headway::core headway::io)
target_compile_definitions(headway_rosbag1 PRIVATE
  HEADWAY_ROSBAG_PLUGIN_BUILD_PATH="$<TARGET_FILE:headway_rosbag>")
# Whatever links the loader gets the module built too.
add_dependencies(headway_rosbag1 headway_rosbag)
