# ffi-vtr on a ROS 1 robot (ffi-repeat --ros --ros-config samples/ros/ros.yaml): the topics it reads and
# writes, and the robot's body and limits. Every key is optional; these are the defaults. Topics can also
# be remapped the ROS way on the command line (image_topic:=/front/image_raw is not needed: give the
# topic here). Axes follow REP-103 (x forward, y left, z up).
ros:
  node_name: ffi_vtr                      # anonymous: a number is appended
  image_topic: /camera/image_raw          # sensor_msgs/Image; a topic ending in /compressed: CompressedImage
  camera_info_topic: /camera/camera_info  # sensor_msgs/CameraInfo; "" for none
  scan_topic: /scan                       # sensor_msgs/LaserScan; "" for no LiDAR (then --no-lidar)
  odom_topic: /odom                       # nav_msgs/Odometry
  cmd_topic: /cmd_vel                     # geometry_msgs/Twist, what the robot is driven with
  master_timeout_s: 5                     # no ROS master within this: refused
robot:
  radius_m: 0.3                # round footprint
  lidar_x_m: 0.0               # LiDAR position in the base frame
  lidar_y_m: 0.0
  max_speed: 0.6               # m/s
  max_turn_rate: 1.2           # rad/s
  max_accel: 0.8               # m/s^2
  max_turn_accel: 3.0          # rad/s^2
