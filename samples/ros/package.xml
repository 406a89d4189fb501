<?xml version="1.0"?>
<!-- Makes ffi-vtr a ROS package for roslaunch: CMake assembles it in <build>/ros/ffi_vtr (this file,
     the launch files and links to the executables); put that folder's parent on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>ffi_vtr</name>
  <version>0.1.0</version>
  <description>FFI-VTR visual teach and repeat: ffi-teach, ffi-repeat and the simulator bridge ffi-sim-ros</description>
  <maintainer email="ffi-vtr@example.org">ffi-vtr developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
