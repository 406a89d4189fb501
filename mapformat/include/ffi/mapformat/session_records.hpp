#pragma once
// Typed records of a raw teach session (DESIGN.md section 4). Times are integer nanoseconds on the
// recorder's clock; poses are metres and radians in the odometry (or world) frame, x forward, y left.
// The rows carry what storage needs (ids, sources); the robot's own messages are ffi/messages/, and
// message_rows.hpp converts between the two.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ffi/messages/camera_intrinsics.hpp"
#include "ffi/messages/time.hpp"

namespace ffi::mapformat {

using msg::Nanoseconds;

// One encoded camera image. `data` holds the file bytes (PNG or JPEG), not raw pixels.
struct CameraFrame {
  std::int64_t id = 0;  // assigned by the writer, increasing with recording order
  Nanoseconds stamp_ns = 0;
  int width = 0;        // pixels
  int height = 0;       // pixels
  std::string encoding; // "png" or "jpeg"
  std::vector<std::uint8_t> data;
};

// One stored 2D LiDAR sweep: msg::LaserScan (angles, REP-117 ranges) with its row id.
struct LaserScan {
  std::int64_t id = 0;
  Nanoseconds stamp_ns = 0;
  double angle_min = 0.0;        // rad
  double angle_increment = 0.0;  // rad
  double range_min = 0.0;        // m
  double range_max = 0.0;        // m
  std::vector<float> ranges;     // m
};

// Wheel odometry: pose in the odometry frame and body velocities.
struct OdometrySample {
  std::int64_t id = 0;
  Nanoseconds stamp_ns = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad
  double v = 0.0, omega = 0.0;           // m/s, rad/s
};

// A velocity command the operator (or the scripted operator) sent to the base.
struct VelocityCommand {
  std::int64_t id = 0;
  Nanoseconds stamp_ns = 0;
  double v = 0.0, omega = 0.0;  // m/s, rad/s
  std::string source;           // "joystick", "keyboard", "scripted", ...
};

// Ground-truth pose from a simulator or motion capture. Evaluation only, never used to navigate.
struct GroundTruthPose {
  std::int64_t id = 0;
  Nanoseconds stamp_ns = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad in the world frame
};

enum class EventLevel { Info, Warning, Error };

struct SessionEvent {
  std::int64_t id = 0;
  Nanoseconds stamp_ns = 0;
  EventLevel level = EventLevel::Info;
  std::string kind;     // "start", "stop", "too_dark", "too_few_features", ...
  std::string message;  // free text for people
};

// Stored as they came from the camera driver.
using msg::CameraIntrinsics;

// Everything about a session that is not a time series.
struct SessionInfo {
  int schema_version = 0;           // filled in by the reader
  std::string software_version;     // filled in by the writer
  std::string session_id;           // unique id (random hex), the map's provenance refers to it
  std::string created_utc;          // ISO 8601, filled in by the writer
  std::string robot;                // free text: robot name or model
  std::string driver;               // "sim", "opencv", "replay", ...
  std::optional<CameraIntrinsics> camera;
  std::string sensor_mounts_json;   // JSON object, see docs/map-format.md
  std::string robot_footprint_json; // JSON object, see docs/map-format.md
  std::string config_yaml;          // the full effective configuration of the recorder
};

}  // namespace ffi::mapformat
