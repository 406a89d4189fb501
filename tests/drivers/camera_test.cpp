// OpenCV cameras: image folders with and without timestamps, video files, bad sources, and a camera
// that stops delivering.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <fstream>
#include <thread>

#include "ffi/drivers/opencv_camera.hpp"
#include "ffi/drivers/threaded_camera.hpp"
#include "synthetic_images.hpp"
#include "temp_dir.hpp"

using namespace ffi::drivers;
using namespace std::chrono_literals;

namespace {

std::filesystem::path imageFolder(const ffi::test::TempDir& dir, int n) {
  const auto folder = dir / "images";
  std::filesystem::create_directories(folder);
  const cv::Mat scene = ffi::test::texturedScene({900, 500}, 1);
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    cv::imwrite((folder / name).string(), ffi::test::window(scene, 10 * i));
  }
  std::ofstream(folder / "notes.txt") << "not an image\n";
  return folder;
}

}  // namespace

TEST(OpenCvCamera, ImageFolderInNameOrderWithTimestamps) {
  ffi::test::TempDir dir;
  const auto folder = imageFolder(dir, 5);
  std::ofstream(dir / "stamps.txt") << "100.0\n100.1\n100.25\n100.3\n100.5\n";
  OpenCvCameraConfig config;
  config.source = folder.string();
  config.timestamps_file = (dir / "stamps.txt").string();
  auto camera = openCamera(config, std::make_shared<WallClock>());
  TimedImage frame;
  std::vector<std::int64_t> stamps;
  while (camera->read(frame, 100ms) == ReadStatus::Ok) {
    EXPECT_EQ(frame.image.size(), cv::Size(640, 480));
    stamps.push_back(frame.stamp_ns);
  }
  ASSERT_EQ(stamps.size(), 5u);
  EXPECT_EQ(stamps[2], 100'250'000'000LL);
  EXPECT_EQ(camera->read(frame, 10ms), ReadStatus::EndOfStream);
}

TEST(OpenCvCamera, ImageFolderWithoutTimestampsUsesTheConfiguredRate) {
  ffi::test::TempDir dir;
  OpenCvCameraConfig config;
  config.source = imageFolder(dir, 3).string();
  config.folder_rate_hz = 20.0;
  auto camera = openCamera(config, std::make_shared<WallClock>());
  TimedImage frame;
  camera->read(frame, 10ms);
  camera->read(frame, 10ms);
  EXPECT_EQ(frame.stamp_ns, 50'000'000);
}

TEST(OpenCvCamera, BadSourcesAreClearErrors) {
  ffi::test::TempDir dir;
  const auto expectError = [](const OpenCvCameraConfig& config, const std::string& words) {
    try {
      openCamera(config, std::make_shared<WallClock>());
      ADD_FAILURE() << "opened " << config.source;
    } catch (const DriverError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expectError({}, "no source given");
  OpenCvCameraConfig missing;
  missing.source = (dir / "nothing.mp4").string();
  expectError(missing, "no such file");
  std::filesystem::create_directories(dir / "empty");
  OpenCvCameraConfig empty;
  empty.source = (dir / "empty").string();
  expectError(empty, "holds no images");
  OpenCvCameraConfig mismatch;
  mismatch.source = imageFolder(dir, 3).string();
  std::ofstream(dir / "two.txt") << "1\n2\n";
  mismatch.timestamps_file = (dir / "two.txt").string();
  expectError(mismatch, "has 2 times for 3 images");
  OpenCvCameraConfig not_video;
  not_video.source = (dir / "two.txt").string();
  expectError(not_video, "cannot open the video file");
  OpenCvCameraConfig no_device;
  no_device.source = "/dev/video97";
  expectError(no_device, "cannot open the V4L2 device");
}

TEST(OpenCvCamera, VideoFile) {
  ffi::test::TempDir dir;
  const auto file = (dir / "clip.avi").string();
  {
    cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(640, 480));
    ASSERT_TRUE(writer.isOpened());
    const cv::Mat scene = ffi::test::texturedScene({900, 500}, 2);
    for (int i = 0; i < 10; ++i) writer.write(ffi::test::window(scene, 5 * i));
  }
  OpenCvCameraConfig config;
  config.source = file;
  auto camera = openCamera(config, std::make_shared<WallClock>());
  TimedImage frame;
  int n = 0;
  std::int64_t last = -1;
  while (camera->read(frame, 100ms) == ReadStatus::Ok) {
    EXPECT_GT(frame.stamp_ns, last);
    last = frame.stamp_ns;
    ++n;
  }
  EXPECT_EQ(n, 10);
}

TEST(ThreadedCamera, ACameraThatStopsIsReportedWithinTheTimeout) {
  auto delivered = std::make_shared<std::atomic<int>>(0);
  ThreadedCamera camera(
      [delivered](cv::Mat& image) {
        if (*delivered >= 3) {
          std::this_thread::sleep_for(10s);  // the device hangs
          return false;
        }
        std::this_thread::sleep_for(5ms);
        image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(*delivered));
        ++*delivered;
        return true;
      },
      "hanging test camera", std::make_shared<WallClock>());
  TimedImage frame;
  int ok = 0;
  for (int i = 0; i < 3; ++i) ok += camera.read(frame, 500ms) == ReadStatus::Ok;
  EXPECT_EQ(ok, 3);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(camera.read(frame, 100ms), ReadStatus::Timeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);  // not waited on forever
}

TEST(ThreadedCamera, EndAndFailureAreReported) {
  ThreadedCamera ends([](cv::Mat&) { return false; }, "ending", std::make_shared<WallClock>());
  TimedImage frame;
  EXPECT_EQ(ends.read(frame, 1s), ReadStatus::EndOfStream);
  ThreadedCamera fails([](cv::Mat&) -> bool { throw std::runtime_error("USB disconnected"); }, "failing",
                       std::make_shared<WallClock>());
  EXPECT_EQ(fails.read(frame, 1s), ReadStatus::Error);
  EXPECT_EQ(fails.lastError(), "USB disconnected");
}
