#include "ffi/drivers/opencv_camera.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "ffi/drivers/threaded_camera.hpp"

namespace ffi::drivers {

namespace {

bool isImageFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" || ext == ".pgm" ||
         ext == ".tif" || ext == ".tiff";
}

class ImageFolderCamera final : public Camera {
 public:
  explicit ImageFolderCamera(const OpenCvCameraConfig& config) : config_(config) {
    for (const auto& entry : std::filesystem::directory_iterator(config.source)) {
      if (entry.is_regular_file() && isImageFile(entry.path())) files_.push_back(entry.path());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw DriverError("camera '" + config.source + "': the folder holds no images (.png, .jpg, ...)");
    if (!config.timestamps_file.empty()) {
      std::ifstream in(config.timestamps_file);
      if (!in) throw DriverError("camera '" + config.source + "': cannot read timestamps file " + config.timestamps_file);
      double seconds = 0.0;
      while (in >> seconds) stamps_.push_back(static_cast<Nanoseconds>(seconds * 1e9));
      if (stamps_.size() != files_.size()) {
        throw DriverError("camera '" + config.source + "': " + config.timestamps_file + " has " +
                          std::to_string(stamps_.size()) + " times for " + std::to_string(files_.size()) + " images");
      }
    }
    if (config.folder_rate_hz <= 0.0) throw DriverError("camera '" + config.source + "': folder_rate_hz must be > 0");
  }

  ReadStatus read(TimedImage& frame, std::chrono::milliseconds) override {
    while (next_ < files_.size()) {
      const std::size_t i = next_++;
      cv::Mat image = cv::imread(files_[i].string(), cv::IMREAD_COLOR);
      if (image.empty()) {
        error_ = files_[i].string() + ": cannot decode the image (skipped)";
        continue;
      }
      frame.image = image;
      frame.stamp_ns = stamps_.empty() ? static_cast<Nanoseconds>(static_cast<double>(i) * 1e9 / config_.folder_rate_hz)
                                       : stamps_[i];
      return ReadStatus::Ok;
    }
    return ReadStatus::EndOfStream;
  }
  std::optional<msg::CameraIntrinsics> intrinsics() const override { return config_.intrinsics; }
  std::string describe() const override { return "image folder " + config_.source + " (" + std::to_string(files_.size()) + " images)"; }
  std::string lastError() const override { return error_; }

 private:
  OpenCvCameraConfig config_;
  std::vector<std::filesystem::path> files_;
  std::vector<Nanoseconds> stamps_;
  std::size_t next_ = 0;
  std::string error_;
};

class VideoFileCamera final : public Camera {
 public:
  explicit VideoFileCamera(const OpenCvCameraConfig& config) : config_(config) {
    if (!capture_.open(config.source) || !capture_.isOpened()) {
      throw DriverError("camera '" + config.source + "': cannot open the video file (unsupported codec or not a video)");
    }
  }
  ReadStatus read(TimedImage& frame, std::chrono::milliseconds) override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) return ReadStatus::EndOfStream;
    const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    frame.stamp_ns = ms > 0.0 ? static_cast<Nanoseconds>(ms * 1e6)
                              : static_cast<Nanoseconds>(static_cast<double>(index_) * 1e9 / (fps > 0.0 ? fps : 30.0));
    ++index_;
    frame.image = image;
    return ReadStatus::Ok;
  }
  std::optional<msg::CameraIntrinsics> intrinsics() const override { return config_.intrinsics; }
  std::string describe() const override { return "video file " + config_.source; }

 private:
  OpenCvCameraConfig config_;
  cv::VideoCapture capture_;
  std::int64_t index_ = 0;
};

class DeviceCamera final : public ThreadedCamera {
 public:
  DeviceCamera(std::shared_ptr<cv::VideoCapture> capture, const OpenCvCameraConfig& config, std::shared_ptr<Clock> clock)
      : ThreadedCamera([capture](cv::Mat& image) { return capture->read(image); }, "V4L2 device " + config.source,
                       std::move(clock)),
        intrinsics_(config.intrinsics) {}
  std::optional<msg::CameraIntrinsics> intrinsics() const override { return intrinsics_; }

 private:
  std::optional<msg::CameraIntrinsics> intrinsics_;
};

bool isDeviceIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

std::unique_ptr<Camera> openCamera(const OpenCvCameraConfig& config, std::shared_ptr<Clock> clock) {
  if (config.source.empty()) throw DriverError("camera: no source given (a device index, /dev/videoN, a video file or an image folder)");
  std::error_code ec;
  const bool device = isDeviceIndex(config.source) || config.source.rfind("/dev/", 0) == 0;
  if (!device) {
    if (std::filesystem::is_directory(config.source, ec)) return std::make_unique<ImageFolderCamera>(config);
    if (!std::filesystem::exists(config.source, ec)) throw DriverError("camera '" + config.source + "': no such file or folder");
    return std::make_unique<VideoFileCamera>(config);
  }
  auto capture = std::make_shared<cv::VideoCapture>();
  const bool opened = isDeviceIndex(config.source) ? capture->open(std::stoi(config.source), cv::CAP_V4L2)
                                                   : capture->open(config.source, cv::CAP_V4L2);
  if (!opened || !capture->isOpened()) {
    throw DriverError("camera '" + config.source + "': cannot open the V4L2 device (does it exist? is another program using it? "
                      "is the user in the 'video' group?)");
  }
  if (config.width > 0) capture->set(cv::CAP_PROP_FRAME_WIDTH, config.width);
  if (config.height > 0) capture->set(cv::CAP_PROP_FRAME_HEIGHT, config.height);
  if (config.fps > 0) capture->set(cv::CAP_PROP_FPS, config.fps);
  return std::make_unique<DeviceCamera>(capture, config, std::move(clock));
}

}  // namespace ffi::drivers
