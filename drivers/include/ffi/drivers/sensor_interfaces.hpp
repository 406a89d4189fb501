#pragma once
// What the runtime sees of the robot: a camera, a 2D LiDAR, a base and a clock. Real hardware, log
// replay and the simulator all implement these; the teach and repeat runtimes use nothing else. They speak
// the robot's message types (ffi/messages/), never storage rows.

#include <opencv2/core.hpp>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "ffi/messages/camera_intrinsics.hpp"
#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/odometry.hpp"
#include "ffi/messages/time.hpp"
#include "ffi/messages/timed_image.hpp"

namespace ffi::drivers {

using msg::Nanoseconds;
using msg::TimedImage;

enum class ReadStatus {
  Ok,          // a new sample was delivered
  Timeout,     // nothing arrived within the timeout: the sensor may have stopped
  EndOfStream, // a log or video ended
  Error,       // the device failed; describe() / lastError() say why
};

const char* toString(ReadStatus status);

class Camera {
 public:
  virtual ~Camera() = default;
  // Waits at most `timeout` for the next frame.
  virtual ReadStatus read(TimedImage& frame, std::chrono::milliseconds timeout) = 0;
  virtual std::optional<msg::CameraIntrinsics> intrinsics() const { return std::nullopt; }
  virtual std::string describe() const = 0;
  virtual std::string lastError() const { return {}; }
  // Frames that arrived but were replaced by a newer one before anyone read them (the reader was busy);
  // drivers that keep only the newest frame count them.
  virtual std::int64_t framesDropped() const { return 0; }
};

class Lidar {
 public:
  virtual ~Lidar() = default;
  virtual ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) = 0;
  virtual std::string describe() const = 0;
};

class Base {
 public:
  virtual ~Base() = default;
  // Velocity command in the robot frame (m/s forward, rad/s counter-clockwise). Bases stop by themselves
  // when commands stop arriving (their own watchdog); stop() stops at once. A real-time base must allow
  // stop() from another thread (BaseWatchdog's) while a command() is in progress.
  virtual void command(double v, double omega) = 0;
  virtual void stop() { command(0.0, 0.0); }
  // The newest wheel odometry, if any arrived since the last call.
  virtual std::optional<msg::Odometry> odometry() = 0;
  virtual std::string describe() const = 0;
};

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Nanoseconds now() const = 0;
  virtual void sleepUntil(Nanoseconds t) = 0;
};

// The system's steady clock, as nanoseconds since an arbitrary start.
class WallClock final : public Clock {
 public:
  Nanoseconds now() const override;
  void sleepUntil(Nanoseconds t) override;
};

// Simulated time: stands still until advanced; sleeping jumps ahead instead of waiting. The simulator
// and replays at "as fast as possible" run on it.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Nanoseconds start = 0) : now_(start) {}
  Nanoseconds now() const override { return now_.load(); }
  void sleepUntil(Nanoseconds t) override;
  void advance(Nanoseconds dt) { now_ += dt; }

 private:
  std::atomic<Nanoseconds> now_;
};

}  // namespace ffi::drivers
