#pragma once
// Cameras through OpenCV: a V4L2 device (by index "0" or path "/dev/video0"), a video file, or a folder
// of images (sorted by name, with an optional timestamps file).

#include <memory>
#include <stdexcept>
#include <string>

#include "ffi/drivers/sensor_interfaces.hpp"

namespace ffi::drivers {

class DriverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OpenCvCameraConfig {
  std::string source;           // "0", "/dev/video0", "run.mp4" or "images/"
  std::string timestamps_file;  // image folders: one capture time in seconds per line, in file-name order
  double folder_rate_hz = 10.0; // image folders without timestamps: frames this far apart (Hz)
  int width = 0, height = 0;    // devices: requested capture size (0 = the driver's default)
  double fps = 0.0;             // devices: requested rate (0 = the driver's default)
  std::optional<msg::CameraIntrinsics> intrinsics;  // from calibration, when known
};

// Throws DriverError naming the source when it cannot be opened (missing file, busy device, empty folder,
// a timestamps file whose line count does not match the images).
std::unique_ptr<Camera> openCamera(const OpenCvCameraConfig& config, std::shared_ptr<Clock> clock);

}  // namespace ffi::drivers
