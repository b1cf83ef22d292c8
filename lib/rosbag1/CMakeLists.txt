# ROS 1 bags through Debian's librosbag-storage and message packages (scripts/setup.sh installs
# them). The packages nest their headers one folder deeper than the includes expect.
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
headway_add_library(rosbag1
  SOURCES src/bag_reader.cpp src/bag_writer.cpp
  DEPENDS headway::core headway::io
  PRIVATE_DEPENDS ${HEADWAY_ROSBAG_LINK})
target_include_directories(headway_rosbag1 SYSTEM PRIVATE ${HEADWAY_ROSBAG_INCLUDE}
                           ${HEADWAY_ROSBAG_NESTED})
