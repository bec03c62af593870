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
