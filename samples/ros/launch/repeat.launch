<!-- Repeat a taught route on a differential-drive robot from its map:
       roslaunch ffi_vtr repeat.launch map:=/data/route.ffimap
     Status on /ffi_vtr/status (diagnostic_msgs/DiagnosticArray), the chosen arc on /ffi_vtr/path
     (nav_msgs/Path), pause with: rostopic pub -1 /ffi_vtr/pause std_msgs/Bool 'data: true' -->
<launch>
  <arg name="map" doc="map file (.ffimap), built with ffi-map build"/>
  <arg name="extra_args" default="" doc="more ffi-repeat options, e.g. '--route office --config repeat.yaml'"/>
  <arg name="out" default="$(env HOME)/.ros/ffi_vtr_repeat" doc="folder for telemetry, summary and log"/>
  <arg name="robot_file" default="$(find ffi_vtr)/ros.yaml" doc="topics, body and limits"/>
  <arg name="image" default="/camera/image_raw"/>
  <arg name="camera_info" default="/camera/camera_info"/>
  <arg name="scan" default="/scan"/>
  <arg name="odom" default="/odom"/>
  <arg name="cmd_vel" default="/cmd_vel" doc="the base's velocity input (put a mux in front to keep a joystick override)"/>
  <node pkg="ffi_vtr" type="ffi-repeat" name="ffi_repeat" output="screen" required="true"
        args="--map $(arg map) --ros --ros-config $(arg robot_file) -o $(arg out) $(arg extra_args)">
    <remap from="/camera/image_raw" to="$(arg image)"/>
    <remap from="/camera/camera_info" to="$(arg camera_info)"/>
    <remap from="/scan" to="$(arg scan)"/>
    <remap from="/odom" to="$(arg odom)"/>
    <remap from="/cmd_vel" to="$(arg cmd_vel)"/>
  </node>
</launch>
