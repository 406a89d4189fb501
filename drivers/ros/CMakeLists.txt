# drivers/ros: the ROS 1 bridge (built when cmake/Ros1.cmake found Debian's ROS 1 packages). The message
# conversions are shared by the live drivers and by ffi-map import-bag. Not part of the installed CMake
# package (its headers need ROS's), so plain static libraries.
add_library(ffi_ros_messages STATIC src/message_conversions.cpp)
add_library(ffi::ros_messages ALIAS ffi_ros_messages)
target_include_directories(ffi_ros_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffi_ros_messages PUBLIC ffi::messages ffi_ros1_bag opencv_core opencv_imgproc opencv_imgcodecs PRIVATE ffi_warnings)
ffi_ros_cxx17(ffi_ros_messages)
