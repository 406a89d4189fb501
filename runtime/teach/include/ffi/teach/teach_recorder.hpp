#pragma once
// The teach recorder: whatever the drivers deliver (camera frames, scans, odometry, the operator's
// commands, ground truth where a simulator has it) goes into a session file, crash-safely (SessionWriter
// commits at least every 0.25 s). It watches the recording and warns: too dark, too few features,
// driving too fast for the keyframe budget, the camera stopping.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/vision/feature_extractor.hpp"

namespace ffi::teach {

struct TeachConfig {
  double camera_timeout_s = 1.0;     // a camera silent for this long is reported (and recording goes on)
  double max_duration_s = 3600.0;
  double too_dark_mean = 30.0;       // mean grey level below this: "too dark"
  int min_features = 150;            // fewer features: "too few features" (checked every feature_check_every frames)
  int feature_check_every = 10;
  double max_speed_mps = 1.0;        // faster: "driving too fast for the keyframe budget"
  std::string encoding = "jpeg";     // jpeg (default: 83 to 92 kB per simulated 640x480 frame) or png (lossless, about 600 kB)
  int jpeg_quality = 85;             // 1..100 (docs/benchmarks.md "Files a robot can afford")
};

// The operator: a command for now, or nullopt when the operator is done (end of the teach run).
struct OperatorInput {
  double v = 0.0, omega = 0.0;
  std::string source = "joystick";
};
using CommandSource = std::function<std::optional<OperatorInput>()>;
// Commands the operator gives the base directly (a joystick or teleop node on a ROS robot), recorded
// but not forwarded: every one since the last call, with the time it was given.
struct ObservedCommand {
  msg::Nanoseconds stamp_ns = 0;
  double v = 0.0, omega = 0.0;
  std::string source = "cmd_vel";
};
using ObservedCommandSource = std::function<std::vector<ObservedCommand>()>;
using GroundTruthSource = std::function<std::optional<mapformat::GroundTruthPose>()>;

struct TeachStatus {
  int frames = 0, scans = 0, odometry = 0, warnings = 0;
  double duration_s = 0.0, distance_m = 0.0;
  int last_features = -1;
  std::string last_warning;
};

class TeachRecorder {
 public:
  // `base`, `lidar`, `extractor`, `commands` and `ground_truth` may be absent (a camera-only recording).
  TeachRecorder(mapformat::SessionWriter& writer, drivers::Camera& camera, drivers::Lidar* lidar, drivers::Base* base,
                drivers::Clock& clock, vision::FeatureExtractor* extractor, TeachConfig config);

  // Records until the operator is done, the camera ends, `stop` is set (Ctrl-C) or max_duration_s passes.
  // `status` is called about once a second.
  void recordObservedCommands(ObservedCommandSource source) { observed_ = std::move(source); }
  TeachStatus run(const CommandSource& commands, const GroundTruthSource& ground_truth, const std::atomic<bool>* stop,
                  const std::function<void(const TeachStatus&)>& status = {});

 private:
  void warn(TeachStatus& s, const std::string& kind, const std::string& message);

  mapformat::SessionWriter& writer_;
  drivers::Camera& camera_;
  drivers::Lidar* lidar_;
  drivers::Base* base_;
  drivers::Clock& clock_;
  vision::FeatureExtractor* extractor_;
  TeachConfig config_;
  ObservedCommandSource observed_;
};

}  // namespace ffi::teach
