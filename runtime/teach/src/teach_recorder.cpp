#include "ffi/teach/teach_recorder.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "ffi/mapformat/message_rows.hpp"

namespace ffi::teach {

TeachRecorder::TeachRecorder(mapformat::SessionWriter& writer, drivers::Camera& camera, drivers::Lidar* lidar,
                             drivers::Base* base, drivers::Clock& clock, vision::FeatureExtractor* extractor, TeachConfig config)
    : writer_(writer), camera_(camera), lidar_(lidar), base_(base), clock_(clock), extractor_(extractor),
      config_(std::move(config)) {}

void TeachRecorder::warn(TeachStatus& s, const std::string& kind, const std::string& message) {
  ++s.warnings;
  s.last_warning = message;
  writer_.addEvent({0, clock_.now(), mapformat::EventLevel::Warning, kind, message});
}

TeachStatus TeachRecorder::run(const CommandSource& commands, const GroundTruthSource& ground_truth,
                               const std::atomic<bool>* stop, const std::function<void(const TeachStatus&)>& status) {
  TeachStatus s;
  const auto t0 = clock_.now();
  auto last_status = t0;
  std::optional<msg::Odometry> last_odom;
  bool camera_silent = false;
  writer_.addEvent({0, t0, mapformat::EventLevel::Info, "start", "teach started: " + camera_.describe()});
  while (!(stop && *stop) && (clock_.now() - t0) / 1e9 < config_.max_duration_s) {
    if (commands) {
      const auto input = commands();
      if (!input) break;  // the operator is done
      if (base_) base_->command(input->v, input->omega);
      writer_.addCommand({0, clock_.now(), input->v, input->omega, input->source});
    }
    if (observed_) {
      for (const auto& c : observed_()) writer_.addCommand({0, c.stamp_ns, c.v, c.omega, c.source});
    }
    drivers::TimedImage frame;
    const auto read = camera_.read(frame, std::chrono::milliseconds(static_cast<long>(config_.camera_timeout_s * 1000)));
    if (read == drivers::ReadStatus::EndOfStream) break;
    if (read != drivers::ReadStatus::Ok) {
      if (!camera_silent) warn(s, "camera_stopped", "no camera frame for " + std::to_string(config_.camera_timeout_s) + " s (" + drivers::toString(read) + ")");
      camera_silent = true;
      continue;
    }
    camera_silent = false;
    std::vector<std::uint8_t> bytes;
    const bool jpeg = config_.encoding == "jpeg";
    cv::imencode(jpeg ? ".jpg" : ".png", frame.image, bytes,
                 jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, config_.jpeg_quality} : std::vector<int>{});
    writer_.addFrame({0, frame.stamp_ns, frame.image.cols, frame.image.rows, jpeg ? "jpeg" : "png", std::move(bytes)});
    ++s.frames;
    // Image checks, cheap ones every frame, features every few frames.
    cv::Mat grey = frame.image;
    if (grey.channels() == 3) cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
    if (cv::mean(grey)[0] < config_.too_dark_mean && s.frames % config_.feature_check_every == 1) {
      warn(s, "too_dark", "frame " + std::to_string(s.frames) + " is too dark (mean grey " + std::to_string(static_cast<int>(cv::mean(grey)[0])) + ")");
    }
    if (extractor_ && s.frames % config_.feature_check_every == 1) {
      s.last_features = static_cast<int>(extractor_->detectAndCompute(frame.image).size());
      if (s.last_features < config_.min_features) {
        warn(s, "too_few_features", "frame " + std::to_string(s.frames) + " has only " + std::to_string(s.last_features) + " features");
      }
    }
    if (lidar_) {
      msg::LaserScan scan;
      while (lidar_->read(scan, std::chrono::milliseconds(0)) == drivers::ReadStatus::Ok) {
        writer_.addScan(mapformat::toRow(scan));
        ++s.scans;
      }
    }
    if (base_) {
      if (auto odom = base_->odometry()) {
        if (last_odom) s.distance_m += std::hypot(odom->x - last_odom->x, odom->y - last_odom->y);
        if (std::abs(odom->v) > config_.max_speed_mps) warn(s, "too_fast", "driving at " + std::to_string(odom->v) + " m/s: too fast for the keyframe budget");
        last_odom = odom;
        writer_.addOdometry(mapformat::toRow(*odom));
        ++s.odometry;
      }
    }
    if (ground_truth) {
      if (auto gt = ground_truth()) writer_.addGroundTruth(*gt);
    }
    s.duration_s = (clock_.now() - t0) / 1e9;
    if (status && clock_.now() - last_status > 1'000'000'000) {
      last_status = clock_.now();
      status(s);
    }
  }
  if (base_) base_->stop();
  writer_.addEvent({0, clock_.now(), mapformat::EventLevel::Info, "stop", "teach ended after " + std::to_string(s.frames) + " frames"});
  writer_.flush();
  s.duration_s = (clock_.now() - t0) / 1e9;
  return s;
}

}  // namespace ffi::teach
