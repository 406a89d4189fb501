#pragma once
// Any recorded session as camera + LiDAR + base, at the recorded rate, faster, or as fast as possible.
// The base reports the recorded odometry up to the replay time and ignores commands (shadow mode):
// this is how ffi-repeat evaluates tracking offline on real recordings.

#include <filesystem>
#include <memory>

#include "ffi/drivers/sensor_interfaces.hpp"

namespace ffi::drivers {

struct ReplayConfig {
  double rate = 1.0;  // 1: recorded rate; 4: four times faster; 0: as fast as the consumer reads
};

class SessionReplay {
 public:
  // Throws MapFormatError for a file that is not a readable session.
  SessionReplay(const std::filesystem::path& session, ReplayConfig config = {},
                std::shared_ptr<Clock> clock = std::make_shared<WallClock>());
  ~SessionReplay();

  Camera& camera();
  Lidar& lidar();
  Base& base();
  // The replay's time: the newest stamp delivered (what timeouts are measured against in shadow mode).
  Clock& clock();
  std::optional<msg::CameraIntrinsics> intrinsics() const;
  // The newest stamp delivered by the camera or the LiDAR so far.
  Nanoseconds replayTime() const;
  // Commands the runtime sent to the (ignored) base.
  std::int64_t commandsIgnored() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::drivers
