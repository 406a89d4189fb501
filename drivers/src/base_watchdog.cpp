#include "ffi/drivers/base_watchdog.hpp"

namespace ffi::drivers {

using SteadyClock = std::chrono::steady_clock;

BaseWatchdog::BaseWatchdog(Base& base, std::chrono::milliseconds timeout, std::function<void(std::chrono::milliseconds)> on_fire)
    : base_(base), timeout_(timeout), on_fire_(std::move(on_fire)), last_command_(SteadyClock::now()) {
  thread_ = std::thread([this] { watch(); });
}

BaseWatchdog::~BaseWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void BaseWatchdog::command(double v, double omega) {
  std::lock_guard call(call_mutex_);
  {
    std::lock_guard lock(mutex_);
    last_command_ = SteadyClock::now();
    moving_ = v != 0.0 || omega != 0.0;
  }
  wake_.notify_all();
  base_.command(v, omega);
}

void BaseWatchdog::stop() {
  std::lock_guard call(call_mutex_);
  {
    std::lock_guard lock(mutex_);
    last_command_ = SteadyClock::now();
    moving_ = false;
  }
  base_.stop();
}

std::optional<msg::Odometry> BaseWatchdog::odometry() {
  std::lock_guard call(call_mutex_);
  return base_.odometry();
}

std::string BaseWatchdog::describe() const { return base_.describe() + " (watchdog " + std::to_string(timeout_.count()) + " ms)"; }

int BaseWatchdog::timesFired() const {
  std::lock_guard lock(mutex_);
  return fired_;
}

void BaseWatchdog::watch() {
  std::unique_lock lock(mutex_);
  while (!quit_) {
    if (!moving_) {
      wake_.wait(lock, [this] { return quit_ || moving_; });
      continue;
    }
    const auto deadline = last_command_ + timeout_;
    if (SteadyClock::now() < deadline) {
      // Wake at the deadline (or earlier for a new command or quitting) and look again.
      wake_.wait_until(lock, deadline, [this] { return quit_; });
      continue;
    }
    const auto since = std::chrono::duration_cast<std::chrono::milliseconds>(SteadyClock::now() - last_command_);
    moving_ = false;
    ++fired_;
    lock.unlock();  // neither the base nor the callback runs under the state lock
    try {
      base_.stop();
    } catch (...) {
      // Nothing more this thread can do; the base's own watchdog is the last line.
    }
    if (on_fire_) on_fire_(since);
    lock.lock();
  }
}

}  // namespace ffi::drivers
