// The base watchdog: a wrapper around any Base that stops it from its own thread when commands stop
// arriving, so a control loop that hangs cannot leave the robot driving on its last command.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "ffi/drivers/base_watchdog.hpp"

namespace {

using SteadyClock = std::chrono::steady_clock;

struct RecordingBase final : ffi::drivers::Base {
  std::mutex mutex;
  std::vector<SteadyClock::time_point> stops;
  int commands = 0;
  void command(double, double) override {
    std::lock_guard lock(mutex);
    ++commands;
  }
  void stop() override {
    std::lock_guard lock(mutex);
    stops.push_back(SteadyClock::now());
  }
  std::optional<ffi::msg::Odometry> odometry() override { return std::nullopt; }
  std::string describe() const override { return "recording base"; }
  std::size_t stopCount() {
    std::lock_guard lock(mutex);
    return stops.size();
  }
};

}  // namespace

TEST(BaseWatchdog, AStepThatBlocksForOneSecondLeadsToAStopWithinTheTimeoutPlus50Ms) {
  RecordingBase base;
  const auto timeout = std::chrono::milliseconds(200);
  std::atomic<int> fired{0};
  ffi::drivers::BaseWatchdog watchdog(base, timeout, [&](std::chrono::milliseconds) { ++fired; });
  watchdog.command(0.4, 0.0);
  const auto commanded = SteadyClock::now();
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the control step hangs
  ASSERT_EQ(base.stopCount(), 1u) << "exactly one stop while the loop hung";
  const auto after = std::chrono::duration_cast<std::chrono::milliseconds>(base.stops[0] - commanded);
  EXPECT_GE(after.count(), timeout.count());
  EXPECT_LE(after.count(), timeout.count() + 50);
  EXPECT_EQ(fired.load(), 1);
  EXPECT_EQ(watchdog.timesFired(), 1);
}

TEST(BaseWatchdog, RegularCommandsKeepTheBaseDrivingAndAStoppedBaseIsLeftAlone) {
  RecordingBase base;
  ffi::drivers::BaseWatchdog watchdog(base, std::chrono::milliseconds(150));
  for (int i = 0; i < 20; ++i) {
    watchdog.command(0.3, 0.1);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(base.stopCount(), 0u);
  EXPECT_EQ(base.commands, 20);
  watchdog.stop();  // passed on at once
  EXPECT_EQ(base.stopCount(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(base.stopCount(), 1u) << "a stopped base does not need the watchdog";
  EXPECT_EQ(watchdog.timesFired(), 0);
  // After it fired, the next command drives again.
  watchdog.command(0.2, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(watchdog.timesFired(), 1);
  watchdog.command(0.2, 0.0);
  EXPECT_EQ(base.commands, 22);
}
