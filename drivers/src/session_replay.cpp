#include "ffi/drivers/session_replay.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>

#include "ffi/mapformat/message_rows.hpp"
#include "ffi/mapformat/session_store.hpp"

namespace ffi::drivers {

struct SessionReplay::Impl {
  Impl(const std::filesystem::path& path, ReplayConfig c, std::shared_ptr<Clock> clk)
      : reader(path), config(c), clock(std::move(clk)), frames(reader.frames()), scans(reader.scans()),
        odometry(reader.odometry()), frame_it(frames.begin()), scan_it(scans.begin()), odom_it(odometry.begin()),
        camera(*this), lidar(*this), base(*this) {
    first_stamp = reader.counts().first_stamp_ns;
    wall_start = clock->now();
  }

  // Waits until the sample's time on the replay clock; false when that is further away than `timeout`.
  bool waitFor(Nanoseconds stamp, std::chrono::milliseconds timeout) {
    if (config.rate <= 0.0) return true;
    const Nanoseconds due = wall_start + static_cast<Nanoseconds>(static_cast<double>(stamp - first_stamp) / config.rate);
    const Nanoseconds limit = clock->now() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    if (due > limit) {
      clock->sleepUntil(limit);
      return false;
    }
    clock->sleepUntil(due);
    return true;
  }

  void advance(Nanoseconds stamp) { replay_time = std::max(replay_time, stamp); }

  struct ReplayCamera final : Camera {
    explicit ReplayCamera(Impl& i) : impl(i) {}
    ReadStatus read(TimedImage& frame, std::chrono::milliseconds timeout) override {
      while (impl.frame_it != impl.frames.end()) {
        const mapformat::CameraFrame& f = *impl.frame_it;
        if (!impl.waitFor(f.stamp_ns, timeout)) return ReadStatus::Timeout;
        cv::Mat image = cv::imdecode(f.data, cv::IMREAD_COLOR);
        const Nanoseconds stamp = f.stamp_ns;
        ++impl.frame_it;
        if (image.empty()) {
          error = "frame at " + std::to_string(stamp) + " ns cannot be decoded (skipped)";
          continue;
        }
        impl.advance(stamp);
        frame = {stamp, image};
        return ReadStatus::Ok;
      }
      return ReadStatus::EndOfStream;
    }
    std::optional<msg::CameraIntrinsics> intrinsics() const override { return impl.reader.info().camera; }
    std::string describe() const override { return "replay of " + impl.reader.path().string() + " (camera)"; }
    std::string lastError() const override { return error; }
    Impl& impl;
    std::string error;
  };

  struct ReplayLidar final : Lidar {
    explicit ReplayLidar(Impl& i) : impl(i) {}
    ReadStatus read(msg::LaserScan& scan, std::chrono::milliseconds timeout) override {
      if (impl.scan_it == impl.scans.end()) return ReadStatus::EndOfStream;
      if (!impl.waitFor(impl.scan_it->stamp_ns, timeout)) return ReadStatus::Timeout;
      scan = mapformat::toMessage(*impl.scan_it);
      ++impl.scan_it;
      impl.advance(scan.stamp_ns);
      return ReadStatus::Ok;
    }
    std::string describe() const override { return "replay of " + impl.reader.path().string() + " (LiDAR)"; }
    Impl& impl;
  };

  struct ReplayBase final : Base {
    explicit ReplayBase(Impl& i) : impl(i) {}
    void command(double, double) override { ++impl.ignored; }
    std::optional<msg::Odometry> odometry() override {
      std::optional<msg::Odometry> newest;
      while (impl.odom_it != impl.odometry.end() && impl.odom_it->stamp_ns <= impl.replay_time) {
        newest = mapformat::toMessage(*impl.odom_it);
        ++impl.odom_it;
      }
      return newest;
    }
    std::string describe() const override { return "replay of " + impl.reader.path().string() + " (base, commands ignored)"; }
    Impl& impl;
  };

  struct ReplayTime final : Clock {
    explicit ReplayTime(Impl& i) : impl(i) {}
    Nanoseconds now() const override { return impl.replay_time; }
    void sleepUntil(Nanoseconds) override {}
    Impl& impl;
  };

  mapformat::SessionReader reader;
  ReplayConfig config;
  std::shared_ptr<Clock> clock;
  mapformat::RecordRange<mapformat::CameraFrame> frames;
  mapformat::RecordRange<mapformat::LaserScan> scans;
  mapformat::RecordRange<mapformat::OdometrySample> odometry;
  mapformat::RecordRange<mapformat::CameraFrame>::iterator frame_it;
  mapformat::RecordRange<mapformat::LaserScan>::iterator scan_it;
  mapformat::RecordRange<mapformat::OdometrySample>::iterator odom_it;
  Nanoseconds first_stamp = 0, wall_start = 0, replay_time = 0;
  std::int64_t ignored = 0;
  ReplayCamera camera;
  ReplayLidar lidar;
  ReplayBase base;
  ReplayTime replay_clock{*this};
};

SessionReplay::SessionReplay(const std::filesystem::path& session, ReplayConfig config, std::shared_ptr<Clock> clock)
    : impl_(std::make_unique<Impl>(session, config, std::move(clock))) {}
SessionReplay::~SessionReplay() = default;
Camera& SessionReplay::camera() { return impl_->camera; }
Lidar& SessionReplay::lidar() { return impl_->lidar; }
Base& SessionReplay::base() { return impl_->base; }
Clock& SessionReplay::clock() { return impl_->replay_clock; }
std::optional<msg::CameraIntrinsics> SessionReplay::intrinsics() const { return impl_->reader.info().camera; }
Nanoseconds SessionReplay::replayTime() const { return impl_->replay_time; }
std::int64_t SessionReplay::commandsIgnored() const { return impl_->ignored; }

}  // namespace ffi::drivers
