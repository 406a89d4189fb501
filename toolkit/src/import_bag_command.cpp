#include "import_bag_command.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

#include "command_support.hpp"
#include "progress_bar.hpp"
#ifdef FFI_HAVE_ROS
#include "import/bag_import.hpp"
#endif

namespace ffi::toolkit {

namespace {

struct ImportBagCli {
  std::string bag, out;
  bool json = false, force = false;
#ifdef FFI_HAVE_ROS
  BagImportOptions options;
#endif
};

}  // namespace

void addImportBagCommand(CLI::App& app) {
  auto o = std::make_shared<ImportBagCli>();
  CLI::App* cmd = app.add_subcommand("import-bag",
                                     "Turn a ROS 1 bag into a teach session (.ffisession) for `ffi-map build`: camera images (Image or "
                                     "CompressedImage), odometry, and optionally LaserScan, the operator's Twist commands and CameraInfo");
  cmd->add_option("bag", o->bag, "ROS 1 bag file (.bag)")->required();
  cmd->add_option("-o,--output", o->out, "session file to write (.ffisession); nothing is left there if the import fails")->required();
  cmd->add_flag("--force", o->force, "replace the output file if it exists");
  cmd->add_flag("--json", o->json, "print the result as JSON");
#ifdef FFI_HAVE_ROS
  auto& b = o->options;
  cmd->add_option("--image-topic", b.image_topic, "camera topic: sensor_msgs/Image (mono8, bgr8, rgb8, bgra8) or sensor_msgs/CompressedImage")
      ->required();
  cmd->add_option("--odom-topic", b.odom_topic, "wheel odometry topic: nav_msgs/Odometry")->required();
  cmd->add_option("--scan-topic", b.scan_topic, "2D LiDAR topic: sensor_msgs/LaserScan");
  cmd->add_option("--cmd-topic", b.cmd_topic, "the operator's velocity commands: geometry_msgs/Twist");
  cmd->add_option("--camera-info-topic", b.camera_info_topic,
                  "sensor_msgs/CameraInfo with the intrinsics (default: <image topic's namespace>/camera_info when the bag has it)");
  cmd->add_option("--encoding", b.encoding, "how raw images are stored in the session: png (lossless) or jpeg")
      ->check(CLI::IsMember({"png", "jpeg"}))
      ->capture_default_str();
  cmd->add_option("--jpeg-quality", b.jpeg_quality, "JPEG quality with --encoding jpeg")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--robot", b.robot, "robot name or model, for the session's metadata");
#endif
  cmd->callback([o] {
#ifdef FFI_HAVE_ROS
    o->options.overwrite = o->force;
    ProgressBar bar;
    const auto t0 = std::chrono::steady_clock::now();
    BagImportResult r;
    try {
      r = importBag(o->bag, o->out, o->options, [&](std::int64_t done, std::int64_t total) {
        bar.update("import-bag", static_cast<int>(done), static_cast<int>(total), "");
      });
    } catch (const BagImportError& e) {
      bar.done();
      throw CommandFailure(kExitError, e.what());
    }
    bar.done();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o->json) {
      nlohmann::json j = {{"bag", o->bag},           {"output", o->out},         {"frames", r.frames},
                          {"skipped_frames", r.skipped_frames}, {"odometry", r.odometry}, {"scans", r.scans},
                          {"commands", r.commands},  {"stamps_from_bag", r.stamps_from_bag}, {"duration_s", r.duration_s},
                          {"intrinsics", r.intrinsics}, {"image_type", r.image_type}, {"topics", r.topics}, {"seconds", wall}};
      std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
      std::cout << o->out << ": " << r.frames << " frames (" << r.image_type << "), " << r.odometry << " odometry, " << r.scans << " scans, "
                << r.commands << " commands over " << r.duration_s << " s" << (r.intrinsics ? "; camera intrinsics from CameraInfo" : "; no CameraInfo")
                << "\n";
      if (r.skipped_frames) std::cout << "  " << r.skipped_frames << " frames outside the odometry's time span were left out\n";
      if (r.stamps_from_bag) std::cout << "  " << r.stamps_from_bag << " messages had no header stamp and took their recording time\n";
      std::cout << "next: ffi-map build " << o->out << " -o route.ffimap\n";
    }
#else
    (void)o;
    throw CommandFailure(kExitError,
                         "this ffi-map was built without ROS 1: install Debian's ROS 1 packages (scripts/install-deps.sh) and rebuild with "
                         "-DFFI_WITH_ROS=ON");
#endif
  });
}

}  // namespace ffi::toolkit
