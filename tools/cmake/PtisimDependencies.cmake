# Every third-party package, found once. All come from Debian (tools/setup).

# ptisim_import_target(NAME INCLUDES dirs... LIBS libs...): an imported target
# for a package whose config gives plain variables only.
function(ptisim_import_target name)
  cmake_parse_arguments(ARG "" "" "INCLUDES;LIBS" ${ARGN})
  if(NOT TARGET ${name})
    add_library(${name} INTERFACE IMPORTED GLOBAL)
    set_target_properties(${name} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${ARG_INCLUDES}"
      INTERFACE_LINK_LIBRARIES "${ARG_LIBS}")
  endif()
endfunction()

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
ptisim_import_target(ptisim::pcl INCLUDES ${PCL_INCLUDE_DIRS}
                     LIBS ${PCL_LIBRARIES} ${PTISIM_PCL_SEGMENTATION})

# GeographicLib ships a Find module in a Debian-specific folder.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
ptisim_import_target(GeographicLib::GeographicLib INCLUDES ${GeographicLib_INCLUDE_DIRS}
                     LIBS ${GeographicLib_LIBRARIES})

# ROS 1 bags (render --format rosbag): Debian's rosbag_storage and message
# headers. Their pkg-config and CMake files do not resolve on Debian 12 (they
# name a pluginlib that is ROS 2's), so the libraries and the include folders
# that bag.h reaches through that pluginlib are found one by one.
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge
            boost_filesystem)
  find_library(PTISIM_ROS_${lib} NAMES ${lib} REQUIRED)
  list(APPEND PTISIM_ROS_LIBS ${PTISIM_ROS_${lib}})
endforeach()
set(PTISIM_ROS_INCLUDES)
foreach(header rosbag/bag.h sensor_msgs/Imu.h tf2_msgs/TFMessage.h
               pluginlib/class_loader.hpp class_loader/class_loader.hpp
               rcpputils/shared_library.hpp rcutils/shared_library.h
               ament_index_cpp/get_package_prefix.hpp)
  string(MAKE_C_IDENTIFIER "${header}" var)
  find_path(PTISIM_ROS_${var} NAMES ${header}
            PATHS /usr/include /usr/include/pluginlib /usr/include/class_loader
                  /usr/include/rcpputils /usr/include/rcutils /usr/include/ament_index_cpp
            NO_DEFAULT_PATH REQUIRED)
  list(APPEND PTISIM_ROS_INCLUDES ${PTISIM_ROS_${var}})
endforeach()
list(REMOVE_DUPLICATES PTISIM_ROS_INCLUDES)
ptisim_import_target(ptisim::rosbag INCLUDES ${PTISIM_ROS_INCLUDES} LIBS ${PTISIM_ROS_LIBS})

# OpenCV's CMake config exposes plain variables; wrap them in one target.
ptisim_import_target(ptisim::opencv INCLUDES ${OpenCV_INCLUDE_DIRS} LIBS ${OpenCV_LIBS})

if(PTISIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PTISIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
