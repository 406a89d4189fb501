<!-- The simulator as a ROS robot (no hardware needed): camera, CameraInfo, LaserScan and Odometry out,
     cmd_vel in, on the default topics of ros.yaml:
       roslaunch ffi_vtr sim.launch world:=$PWD/samples/worlds/office.yaml
     For its scripted operator to drive the world's teach path with cmd_vel (as a joystick would), pass
     the option operator (two dashes) in extra_args; docs/ros.md shows the command. -->
<launch>
  <arg name="world" doc="simulator world (YAML)"/>
  <arg name="scenario" default="static"/>
  <arg name="extra_args" default="" doc="more ffi-sim-ros options: '--operator' drives the teach path"/>
  <node pkg="ffi_vtr" type="ffi-sim-ros" name="ffi_sim" output="screen" required="true"
        args="--world $(arg world) --scenario $(arg scenario) $(arg extra_args)"/>
</launch>
