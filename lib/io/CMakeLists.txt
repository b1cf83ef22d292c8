headway_add_library(io
  SOURCES src/error.cpp src/atomic_file.cpp src/text_reader.cpp src/yaml_util.cpp
          src/camera_yaml.cpp src/trajectory_io.cpp src/sequence.cpp src/g2o.cpp src/laser_io.cpp
          src/map_server.cpp src/binary_io.cpp src/manifest.cpp src/roadway_io.cpp src/config.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS yaml-cpp ZLIB::ZLIB ${OpenCV_LIBS})
