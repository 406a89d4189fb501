<!-- Teach a route on a differential-drive robot: the operator drives with the joystick (cmd_vel), ffi-teach
     records camera, LiDAR, odometry and the commands; Ctrl-C (or roslaunch's shutdown) ends the session.
       roslaunch ffi_vtr teach.launch session:=/data/route.ffisession
     The robot's topics are remapped here, so the robot file can stay at its defaults. -->
<launch>
  <arg name="session" doc="session file to write (.ffisession)"/>
  <arg name="robot_file" default="$(find ffi_vtr)/ros.yaml" doc="topics, body and limits"/>
  <arg name="image" default="/camera/image_raw" doc="sensor_msgs/Image (or .../compressed)"/>
  <arg name="camera_info" default="/camera/camera_info"/>
  <arg name="scan" default="/scan"/>
  <arg name="odom" default="/odom"/>
  <arg name="cmd_vel" default="/cmd_vel" doc="what the joystick drives the base with"/>
  <node pkg="ffi_vtr" type="ffi-teach" name="ffi_teach" output="screen" required="true"
        args="--ros --ros-config $(arg robot_file) -o $(arg session)">
    <remap from="/camera/image_raw" to="$(arg image)"/>
    <remap from="/camera/camera_info" to="$(arg camera_info)"/>
    <remap from="/scan" to="$(arg scan)"/>
    <remap from="/odom" to="$(arg odom)"/>
    <remap from="/cmd_vel" to="$(arg cmd_vel)"/>
  </node>
</launch>
