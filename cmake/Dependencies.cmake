# Every third-party dependency, found once, from Debian 12's packages (scripts/setup.sh installs
# them). Imported targets only.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
# The libraries and the headway binary use these; imgcodecs (which loads GDAL and some 140 shared
# libraries, 0.13 s at every start) only in tests and benchmarks. Images: libpng and libjpeg.
set(HEADWAY_OPENCV_LIBS opencv_core opencv_imgproc opencv_features2d opencv_calib3d)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
# libdeflate (no CMake package in Debian 12's 1.14): the PNGs' streams, lib/io/src/png_direct.cpp;
# liblzf: the PCD files' binary-compressed blocks, lib/io/src/pcd_direct.cpp. FLANN's headers
# (libflann-dev, which PCL needs too), whose index code calls liblz4: the outlier filter's k-d
# tree, lib/pointcloud/src/filters.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(LIBLZF REQUIRED IMPORTED_TARGET liblzf)
pkg_check_modules(LIBLZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(Threads REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(octomap 1.9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)

# Ceres must have been built with SuiteSparse (CHOLMOD) for sparse pose-graph solves.
find_package(Ceres 2.1 QUIET COMPONENTS SuiteSparse)
if(NOT Ceres_FOUND)
  message(FATAL_ERROR
    "Headway needs Ceres >= 2.1 built with SuiteSparse (CHOLMOD); none was found. "
    "On Debian 12: apt-get install libceres-dev libsuitesparse-dev (scripts/setup.sh does).")
endif()

# Only the PCL components Headway uses. pcl_io links VTK, whose Debian 12 config names the
# MPI::MPI_C target without finding MPI itself, so MPI is found first (mpi-default-dev).
find_package(MPI REQUIRED COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters kdtree search features registration)

if(HEADWAY_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
