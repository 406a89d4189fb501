#pragma once
// What ffi-repeat --ros tells operators and RViz, and how they pause it:
//   status_topic  diagnostic_msgs/DiagnosticArray, one status "ffi_vtr repeat" per control cycle: level OK
//                 while driving or paused, WARN on a safety stop, ERROR on a fault; the message says the
//                 decision and why; the values carry the tracked keyframe, state, stop reason, command,
//                 inliers, p(straight), frames dropped;
//   path_topic    nav_msgs/Path in the base frame: the chosen candidate (the commanded arc over the
//                 candidates' horizon; a single pose when stopped);
//   pause_topic   std_msgs/Bool in: true pauses (the loop stops the base and goes on localising),
//                 false resumes.
// The header includes no ROS header (ffi-repeat is C++20); the source is C++17.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "ffi/ros/ros_drivers.hpp"

namespace ffi::ros1 {

struct RepeatStatusTopicNames {
  std::string status_topic = "/ffi_vtr/status";
  std::string path_topic = "/ffi_vtr/path";
  std::string pause_topic = "/ffi_vtr/pause";
  std::string base_frame = "base_link";
};

// One control cycle as operators see it (from ffi-repeat's CycleRecord).
struct RepeatStatus {
  std::string route;
  std::size_t tracked = 0, keyframes = 0;
  std::string state;          // tracking state ("tracking", "lost", ...); empty: no frame this cycle
  std::string decision;       // "drive" or "stop"
  std::string stop_reason;    // "none" when driving
  std::string stop_detail;
  bool fault = false;
  double v = 0.0, omega = 0.0;  // commanded, m/s and rad/s
  std::optional<int> inliers;   // of the tracked keyframe's match
  double p_straight = 1.0;
  bool detouring = false;
  std::int64_t frames_dropped = 0;
};

class RepeatStatusTopics {
 public:
  RepeatStatusTopics(RosNode& node, const RepeatStatusTopicNames& names, std::string hardware_id);
  ~RepeatStatusTopics();
  // `horizon_s`: how far ahead the chosen arc is drawn.
  void publish(const RepeatStatus& status, double horizon_s);
  bool pauseRequested() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::ros1
