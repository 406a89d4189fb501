#pragma once
// The simulated world as plain data (loaded from YAML by world_loader.hpp). Metres, radians, world frame
// with z up; colours are RGB 0..255 in files and BGR in images.

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace ffi::sim {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

struct TextureSpec {
  std::string name;
  std::string kind;          // bricks, posters, foliage, tiles, stones, plain, file
  std::string file;          // kind == file: image path (relative to the world file)
  unsigned seed = 1;
  cv::Vec3b colour{128, 128, 128};  // base colour (BGR)
  double tile_m = 2.0;       // metres one texture image covers
  int shift_px = 0;          // kind == file: the image's columns rolled right by this (wrapping), e.g. to
                             // align a photograph of another season with the data set's ground truth
};

struct WallSpec {
  Vec2 from, to;
  double height = 2.5;
  std::string texture;
};

struct BoxSpec {
  Vec2 centre;
  Vec2 size{1.0, 1.0};  // along its own x and y
  double yaw = 0.0;
  double height = 1.0;
  std::string texture;
  bool added_by_scenario = false;  // not there when the route was taught: may stand on the teach path
};

struct PillarSpec {
  Vec2 centre;
  double radius = 0.2;
  double height = 2.5;
  std::string texture;
};

struct AgentSpec {
  std::string name;
  std::string shape = "cylinder";  // cylinder or box
  double radius = 0.25;            // cylinder radius, or half the box side
  double height = 1.7;
  std::string texture;
  std::vector<Vec2> waypoints;
  double speed = 1.0;                   // m/s
  bool loop = false;                    // back to the first waypoint at the end, or stop at the last
  double start_when_robot_within = 0.0; // m; 0 = start at time 0
  double pause_s = 0.0;                 // wait at each waypoint (a person stopping in the path)
};

struct Lighting {
  double gain = 1.0;   // multiplies intensities
  double gamma = 1.0;  // output = 255 * (gain * input / 255) ^ gamma
};

struct CameraSpec {
  int width = 640, height = 480;
  double fx = 500.0, fy = 500.0, cx = 320.0, cy = 240.0;
  double mount_x = 0.2, mount_y = 0.0, mount_z = 1.0, mount_yaw = 0.0;  // in the robot frame
  double rate_hz = 15.0;
  double noise_sigma = 2.0;       // grey levels of Gaussian pixel noise
  double exposure_s = 0.02;       // motion blur: how long the shutter is open
  double exposure_jitter = 0.0;   // auto-exposure flicker: each frame's gain varies by up to +- this fraction
  bool motion_blur = true;
};

struct LidarSpec {
  int beams = 360;
  double fov = 2.0 * 3.141592653589793;  // rad, centred on the mount's x axis
  double range_min = 0.1, range_max = 20.0;  // m
  double rate_hz = 10.0;
  double noise_sigma = 0.01;  // m
  double dropout = 0.01;      // probability of a missing return per beam
  double mount_x = 0.0, mount_y = 0.0, mount_z = 0.3;
};

struct RobotSpec {
  double radius = 0.3;          // footprint (m)
  double max_speed = 0.6;       // m/s
  double max_turn_rate = 1.2;   // rad/s
  double max_accel = 0.8;       // m/s^2
  double max_turn_accel = 3.0;  // rad/s^2
  std::optional<cv::Vec3d> start;  // x, y, theta; default: first teach waypoint, facing the second
};

struct BaseSpec {
  double latency_s = 0.05;          // command to wheels
  double command_timeout_s = 0.5;   // no command for this long: the base stops by itself
  double slip_sigma = 0.02;         // relative noise of the realised speeds
  double odom_scale_error = 0.01;   // odometry distance = true distance * (1 + this)
  double odom_heading_drift = 0.005;  // rad of heading error per metre travelled
  double odom_noise_sigma = 0.002;  // rad per sqrt(m) random walk of the odometry heading
};

struct World {
  std::string name;
  std::string file;  // where it was loaded from
  unsigned seed = 1;
  std::vector<TextureSpec> textures;
  std::string floor_texture, ceiling_texture;
  double ceiling_height = 0.0;  // 0: open sky
  cv::Vec3b sky_colour{235, 206, 170};  // BGR
  Lighting lighting;
  std::vector<WallSpec> walls;
  std::vector<BoxSpec> boxes;
  std::vector<PillarSpec> pillars;
  std::vector<AgentSpec> agents;
  std::vector<Vec2> teach_path;
  RobotSpec robot;
  CameraSpec camera;
  LidarSpec lidar;
  BaseSpec base;
  std::string scenario;  // the scenario applied, "" for the file as written
};

}  // namespace ffi::sim
