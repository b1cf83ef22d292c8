headway_add_library(odometry
  SOURCES src/rgbd_odometry.cpp src/color_calibration.cpp src/feature_pairs.cpp src/depth_maps.cpp
          src/ransac.cpp src/icp.cpp src/keyframe_window.cpp src/pair_registrar.cpp
  DEPENDS headway::core headway::features
  PRIVATE_DEPENDS fmt::fmt headway::backend ${HEADWAY_OPENCV_LIBS} Threads::Threads)
