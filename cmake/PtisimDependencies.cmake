# Every third-party package, found once. All come from Debian (tools/setup).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
# PCL: only what we use (statistical outlier removal, Euclidean clusters), so the config
# does not drag in its visualisation stack.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters)
# The segmentation component would pull in VTK (and its MPI) through PCL's
# config: its library is taken directly.
find_library(PTISIM_PCL_SEGMENTATION NAMES pcl_segmentation REQUIRED)
if(NOT TARGET ptisim::pcl)
  add_library(ptisim::pcl INTERFACE IMPORTED)
  set_target_properties(ptisim::pcl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${PCL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${PCL_LIBRARIES};${PTISIM_PCL_SEGMENTATION}")
endif()

# GeographicLib ships a Find module in a Debian-specific folder.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()

# OpenCV's CMake config exposes plain variables; wrap them in one target.
if(NOT TARGET ptisim::opencv)
  add_library(ptisim::opencv INTERFACE IMPORTED)
  set_target_properties(ptisim::opencv PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OpenCV_LIBS}")
endif()

if(PTISIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PTISIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
