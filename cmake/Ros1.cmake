# ROS 1 from Debian's own packages (ros-core, libroscpp-dev, librosbag-storage-dev, the message
# packages): sets FFI_HAVE_ROS and defines two interface targets,
#   ffi_ros1_bag   - reading and writing ROS 1 bags (rosbag_storage) with the message types;
#   ffi_ros1_node  - a live node (roscpp) with the message types.
# Missing packages leave FFI_HAVE_ROS off and the rest of the project builds without the bridge.
#
# Headers and libraries are found directly rather than through the packages' CMake configurations:
# those run catkin and ament Python scripts at configure time (they fail under a pyenv or virtualenv
# Python that lacks Debian's catkin_pkg, and they define targets of their own such as gtest).

set(FFI_HAVE_ROS OFF)
if(NOT FFI_WITH_ROS)
  message(STATUS "ROS 1 bridge: off (FFI_WITH_ROS=OFF)")
  return()
endif()

set(_ffi_ros_missing "")
foreach(header rosbag/bag.h ros/ros.h ros/time.h sensor_msgs/Image.h sensor_msgs/CompressedImage.h sensor_msgs/CameraInfo.h
               sensor_msgs/LaserScan.h sensor_msgs/PointCloud2.h nav_msgs/Odometry.h nav_msgs/Path.h geometry_msgs/Twist.h
               std_msgs/Bool.h diagnostic_msgs/DiagnosticArray.h rosgraph_msgs/Clock.h)
  string(MAKE_C_IDENTIFIER "${header}" _id)
  find_path(FFI_ROS_INC_${_id} ${header})
  if(NOT FFI_ROS_INC_${_id})
    list(APPEND _ffi_ros_missing ${header})
  endif()
endforeach()
# rosbag's headers include pluginlib, class_loader, rcpputils, rcutils and ament_index_cpp, which Debian
# installs one folder deeper (/usr/include/<name>/<name>/...).
set(_ffi_ros_nested "")
foreach(name pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(FFI_ROS_NESTED_${name} ${name} PATH_SUFFIXES ${name} NO_DEFAULT_PATH PATHS /usr/include /usr/local/include)
  if(FFI_ROS_NESTED_${name} AND EXISTS "${FFI_ROS_NESTED_${name}}/${name}")
    list(APPEND _ffi_ros_nested "${FFI_ROS_NESTED_${name}}")
  else()
    list(APPEND _ffi_ros_missing "${name} headers")
  endif()
endforeach()
foreach(lib rosbag_storage roscpp roscpp_serialization rostime rosconsole cpp_common xmlrpcpp console_bridge)
  find_library(FFI_ROS_LIB_${lib} ${lib})
  if(NOT FFI_ROS_LIB_${lib})
    list(APPEND _ffi_ros_missing lib${lib})
  endif()
endforeach()
if(_ffi_ros_missing)
  message(STATUS "ROS 1 bridge: not built (missing: ${_ffi_ros_missing}; scripts/install-deps.sh installs Debian's ROS 1 packages)")
  return()
endif()

add_library(ffi_ros1_bag INTERFACE)
target_include_directories(ffi_ros1_bag SYSTEM INTERFACE ${_ffi_ros_nested})
target_link_libraries(ffi_ros1_bag INTERFACE ${FFI_ROS_LIB_rosbag_storage} ${FFI_ROS_LIB_roscpp_serialization} ${FFI_ROS_LIB_rostime}
                      ${FFI_ROS_LIB_cpp_common} ${FFI_ROS_LIB_console_bridge})
add_library(ffi_ros1_node INTERFACE)
target_link_libraries(ffi_ros1_node INTERFACE ${FFI_ROS_LIB_roscpp} ${FFI_ROS_LIB_rosconsole} ${FFI_ROS_LIB_xmlrpcpp}
                      ${FFI_ROS_LIB_roscpp_serialization} ${FFI_ROS_LIB_rostime} ${FFI_ROS_LIB_cpp_common})
find_program(FFI_ROSMASTER rosmaster)
# ROS 1's generated message headers use std::allocator<void>::rebind, which C++20 removed: a translation
# unit that includes them compiles as C++17 (the project's other code is C++20). Keep such files to the
# ROS edge, including only headers that are C++17 too.
# (Per source file: a source's options come after the target's -std=c++20 on the command line.)
function(ffi_ros_cxx17 target)
  get_target_property(sources ${target} SOURCES)
  set_source_files_properties(${sources} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS -std=gnu++17)
endfunction()
set(FFI_HAVE_ROS ON)
message(STATUS "ROS 1 bridge: on (rosmaster: ${FFI_ROSMASTER})")
