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
# Also the robot's side of the topics (ffi-sim-ros) and ffi-repeat's status topics.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
add_library(ffi_ros_drivers STATIC src/ros_drivers.cpp src/cloud_to_scan.cpp src/robot_side_topics.cpp src/repeat_status_topics.cpp)
add_library(ffi::ros_drivers ALIAS ffi_ros_drivers)
target_include_directories(ffi_ros_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ffi_ros_drivers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ffi_ros_drivers PUBLIC ffi::drivers PRIVATE ffi_ros_messages ffi_ros1_node ${PCL_LIBRARIES} ffi_warnings)
ffi_ros_cxx17(ffi_ros_drivers)
# PCL's Debian build is baseline x86-64: the file holding PCL objects must use its Eigen alignment
# (as runtime/repeat's obstacle_grid.cpp does).
if(FFI_HAS_X86_64_V3)
  set_source_files_properties(src/cloud_to_scan.cpp TARGET_DIRECTORY ffi_ros_drivers PROPERTIES COMPILE_OPTIONS "-std=gnu++17;-march=x86-64")
endif()

# "The robot" over ROS for the driver factory (C++20: it includes no ROS header).
add_library(ffi_ros_robot STATIC src/ros_robot.cpp)
target_include_directories(ffi_ros_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffi_ros_robot PUBLIC ffi::robot PRIVATE ffi_ros_drivers ffi_warnings)

# ffi-sim-ros: the simulator behind ROS topics, as a robot's drivers publish them (C++20: no ROS header).
add_executable(ffi-sim-ros app/ffi_sim_ros_main.cpp)
target_link_libraries(ffi-sim-ros PRIVATE ffi_ros_drivers ffi::cli ffi::robot CLI11::CLI11 nlohmann_json::nlohmann_json ffi_warnings)
install(TARGETS ffi-sim-ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A ROS package for roslaunch (samples/ros/launch): <build>/ros/ffi_vtr holds package.xml, the robot file,
# the launch files and links to the executables. ROS_PACKAGE_PATH=<build>/ros makes `roslaunch ffi_vtr
# repeat.launch` find them.
set(FFI_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros/ffi_vtr)
add_custom_target(ffi_ros_package ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FFI_ROS_PACKAGE_DIR}/bin
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_SOURCE_DIR}/samples/ros/package.xml ${FFI_ROS_PACKAGE_DIR}/package.xml
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_SOURCE_DIR}/samples/ros/ros.yaml ${FFI_ROS_PACKAGE_DIR}/ros.yaml
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_SOURCE_DIR}/samples/ros/launch ${FFI_ROS_PACKAGE_DIR}/launch
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:ffi-teach> ${FFI_ROS_PACKAGE_DIR}/bin/ffi-teach
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:ffi-repeat> ${FFI_ROS_PACKAGE_DIR}/bin/ffi-repeat
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:ffi-sim-ros> ${FFI_ROS_PACKAGE_DIR}/bin/ffi-sim-ros
  DEPENDS ffi-teach ffi-repeat ffi-sim-ros
  COMMENT "ROS package ffi_vtr for roslaunch in ${FFI_ROS_PACKAGE_DIR}")
