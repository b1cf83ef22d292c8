headway_add_library(laser
  SOURCES src/occupancy.cpp src/probability_grid.cpp src/scan_matching.cpp src/slam.cpp
          src/odometry_noise.cpp src/pair_refinement.cpp src/motion_fusion.cpp
          src/local_trajectory.cpp src/loop_closure.cpp src/scan_evidence.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS fmt::fmt headway::backend Ceres::ceres ${HEADWAY_OPENCV_LIBS} Threads::Threads)
