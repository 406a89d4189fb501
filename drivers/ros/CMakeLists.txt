# drivers/ros: the ROS 1 bridge (built when cmake/Ros1.cmake found Debian's ROS 1 packages). The message
# conversions are shared by the live drivers and by ffi-map import-bag. Not part of the installed CMake
# package (its headers need ROS's), so plain static libraries.
add_library(ffi_ros_messages STATIC src/message_conversions.cpp)
add_library(ffi::ros_messages ALIAS ffi_ros_messages)
target_include_directories(ffi_ros_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffi_ros_messages PUBLIC ffi::messages ffi_ros1_bag opencv_core opencv_imgproc opencv_imgcodecs PRIVATE ffi_warnings)
ffi_ros_cxx17(ffi_ros_messages)

# The driver interfaces over ROS topics (camera, LiDAR, base, clock). The public header includes no ROS
# header (the C++20 code that opens the robot includes it); the sources are C++17.
add_library(ffi_ros_drivers STATIC src/ros_drivers.cpp)
add_library(ffi::ros_drivers ALIAS ffi_ros_drivers)
target_include_directories(ffi_ros_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffi_ros_drivers PUBLIC ffi::drivers PRIVATE ffi_ros_messages ffi_ros1_node ffi_warnings)
ffi_ros_cxx17(ffi_ros_drivers)

# "The robot" over ROS for the driver factory (C++20: it includes no ROS header).
add_library(ffi_ros_robot STATIC src/ros_robot.cpp)
target_include_directories(ffi_ros_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffi_ros_robot PUBLIC ffi::robot PRIVATE ffi_ros_drivers ffi_warnings)
