#pragma once
// A watchdog around any Base: on its own thread, it stops the base when no velocity command arrived for
// `timeout`, so a control loop that hangs (a blocked driver call, a stage that never returns) cannot leave
// the robot driving on its last command. It watches real (steady) time, because a hung loop is a
// real-time event. After it fired, the next command drives again; stop() is always passed on at once.
//
// The loop's calls into the wrapped base are serialised among themselves; the watchdog thread calls the
// base's stop() without waiting for them, so a command() that hangs inside the driver cannot hold the
// watchdog back. The wrapped base's stop() must therefore be safe to call from another thread while a
// command() is in progress (sensor_interfaces.hpp).

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "ffi/drivers/sensor_interfaces.hpp"

namespace ffi::drivers {

class BaseWatchdog final : public Base {
 public:
  // `on_fire` (optional) is called on the watchdog thread after it stopped the base (for a log line).
  BaseWatchdog(Base& base, std::chrono::milliseconds timeout, std::function<void(std::chrono::milliseconds since_command)> on_fire = {});
  ~BaseWatchdog() override;
  BaseWatchdog(const BaseWatchdog&) = delete;
  BaseWatchdog& operator=(const BaseWatchdog&) = delete;

  void command(double v, double omega) override;
  void stop() override;
  std::optional<msg::Odometry> odometry() override;
  std::string describe() const override;

  int timesFired() const;

 private:
  void watch();

  Base& base_;
  const std::chrono::milliseconds timeout_;
  std::function<void(std::chrono::milliseconds)> on_fire_;
  mutable std::mutex mutex_;       // the watchdog's state below
  std::mutex call_mutex_;          // the loop's calls into the base
  std::condition_variable wake_;
  std::chrono::steady_clock::time_point last_command_;
  bool moving_ = false;  // the last command was not a stop, and the watchdog has not fired since
  bool quit_ = false;
  int fired_ = 0;
  std::thread thread_;
};

}  // namespace ffi::drivers
