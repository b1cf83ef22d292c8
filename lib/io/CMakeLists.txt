headway_add_library(io
  SOURCES src/atomic_file.cpp src/sequence_frames.cpp src/text_reader.cpp src/yaml_util.cpp
          src/camera_yaml.cpp src/trajectory_io.cpp src/sequence.cpp src/g2o.cpp src/laser_io.cpp
          src/map_server.cpp src/binary_io.cpp src/manifest.cpp src/roadway_io.cpp src/config.cpp
          src/cloud_io.cpp src/image_io.cpp src/survey_io.cpp src/run_cache.cpp src/file_state.cpp
          src/png_direct.cpp src/pcd_direct.cpp
  DEPENDS headway::core headway::pointcloud opencv_core ${OCTOMAP_LIBRARIES}
  PRIVATE_DEPENDS fmt::fmt yaml-cpp ZLIB::ZLIB PNG::PNG JPEG::JPEG PkgConfig::LIBDEFLATE PkgConfig::LIBLZF ${HEADWAY_OPENCV_LIBS})
# OctoMap ships include directories, not imported targets with usage requirements.
target_include_directories(headway_io SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
