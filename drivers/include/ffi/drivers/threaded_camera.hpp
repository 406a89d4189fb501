#pragma once
// Runs a blocking frame grabber (a V4L2 device, a network stream) on its own thread, so that read()
// can give up after a timeout: a camera that stops delivering is reported, never waited on forever.

#include <functional>
#include <memory>

#include "ffi/drivers/sensor_interfaces.hpp"

namespace ffi::drivers {

class ThreadedCamera : public Camera {
 public:
  // `grab` blocks until a frame is available; it returns false when the source ended or failed.
  using Grabber = std::function<bool(cv::Mat&)>;
  ThreadedCamera(Grabber grab, std::string description, std::shared_ptr<Clock> clock);
  // Does not wait for a grabber stuck inside a dead device: the grab thread is left to finish alone.
  ~ThreadedCamera() override;

  ReadStatus read(TimedImage& frame, std::chrono::milliseconds timeout) override;
  std::string describe() const override { return description_; }
  std::string lastError() const override;
  std::int64_t framesDropped() const override;

 private:
  struct Shared;  // what the grab thread and read() share; outlives this object if the thread is stuck
  static void grabLoop(const std::shared_ptr<Shared>& shared);
  std::shared_ptr<Shared> shared_;
  std::string description_;
};

}  // namespace ffi::drivers
