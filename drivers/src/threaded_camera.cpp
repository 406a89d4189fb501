#include "ffi/drivers/threaded_camera.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace ffi::drivers {

struct ThreadedCamera::Shared {
  Grabber grab;
  std::shared_ptr<Clock> clock;
  std::mutex mutex;
  std::condition_variable fresh;
  std::optional<TimedImage> latest;  // newest frame not yet read (older ones are dropped)
  bool ended = false;
  std::string error;
  std::atomic<bool> stop{false};
  std::atomic<bool> finished{false};
  std::int64_t dropped = 0;
};

ThreadedCamera::ThreadedCamera(Grabber grab, std::string description, std::shared_ptr<Clock> clock)
    : shared_(std::make_shared<Shared>()), description_(std::move(description)) {
  shared_->grab = std::move(grab);
  shared_->clock = std::move(clock);
  std::thread([s = shared_] {
    grabLoop(s);
    s->finished = true;
  }).detach();
}

ThreadedCamera::~ThreadedCamera() {
  shared_->stop = true;
  // Give a healthy grabber a moment to notice; a stuck one keeps only `shared_` alive.
  for (int i = 0; i < 50 && !shared_->finished; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

void ThreadedCamera::grabLoop(const std::shared_ptr<Shared>& s) {
  while (!s->stop) {
    cv::Mat image;
    bool ok = false;
    std::string error;
    try {
      ok = s->grab(image);
    } catch (const std::exception& e) {
      error = e.what();
    }
    const Nanoseconds stamp = s->clock->now();
    std::lock_guard lock(s->mutex);
    if (!ok || image.empty()) {
      s->ended = true;
      s->error = error;
      s->fresh.notify_all();
      return;
    }
    if (s->latest) ++s->dropped;  // nobody read the previous one
    s->latest = TimedImage{stamp, image};
    s->fresh.notify_all();
  }
}

ReadStatus ThreadedCamera::read(TimedImage& frame, std::chrono::milliseconds timeout) {
  std::unique_lock lock(shared_->mutex);
  if (!shared_->fresh.wait_for(lock, timeout, [this] { return shared_->latest.has_value() || shared_->ended; })) {
    return ReadStatus::Timeout;
  }
  if (shared_->latest) {
    frame = std::move(*shared_->latest);
    shared_->latest.reset();
    return ReadStatus::Ok;
  }
  return shared_->error.empty() ? ReadStatus::EndOfStream : ReadStatus::Error;
}

std::int64_t ThreadedCamera::framesDropped() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->dropped;
}

std::string ThreadedCamera::lastError() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->error;
}

}  // namespace ffi::drivers
