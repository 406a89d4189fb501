// ffi-map import-bag: ROS 1 bags (written here with Debian's rosbag storage library) become teach
// sessions; a bag from a simulator teach builds the same map as the session it came from; and every bad
// bag is refused by name with nothing left behind.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "bag_writer.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "import/bag_structure.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;

namespace {

struct Import {
  ffi::test::CommandResult result;
  std::filesystem::path out;
};

Import importBag(const ffi::test::TempDir& dir, const std::filesystem::path& bag, const std::string& extra = "") {
  Import r;
  r.out = dir / "teach.ffisession";
  r.result = runCommand(std::string(FFI_MAP_EXE) + " import-bag " + bag.string() + " -o " + r.out.string() +
                            " --image-topic /camera/image_raw --odom-topic /odom --scan-topic /scan --cmd-topic /cmd_vel " + extra,
                        dir.path());
  return r;
}

// Refused with exit 2 and a message containing `says`; no session and no .partial left.
void expectRefused(const Import& r, const std::string& says) {
  EXPECT_EQ(r.result.exit_code, 2) << r.result.out << r.result.err;
  EXPECT_NE(r.result.err.find(says), std::string::npos) << r.result.err;
  EXPECT_FALSE(std::filesystem::exists(r.out));
  EXPECT_FALSE(std::filesystem::exists(r.out.string() + ".partial"));
}

std::filesystem::path bagWith(const ffi::test::TempDir& dir, const ffi::test::SyntheticBag& spec, cv::Mat* first = nullptr) {
  const auto path = dir / "in.bag";
  const cv::Mat image = ffi::test::writeSyntheticBag(path, spec);
  if (first) *first = image;
  return path;
}

}  // namespace

TEST(BagImport, ImagesOdometryScansCommandsAndIntrinsicsBecomeASession) {
  ffi::test::TempDir dir;
  cv::Mat original;
  const auto r = importBag(dir, bagWith(dir, {}, &original), "--json --encoding png");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const auto j = nlohmann::json::parse(r.result.out);
  EXPECT_EQ(j["frames"], 40);
  EXPECT_EQ(j["scans"], 41);
  EXPECT_EQ(j["commands"], 41);
  EXPECT_GE(j["odometry"].get<int>(), 80);
  EXPECT_EQ(j["image_type"], "sensor_msgs/Image");
  EXPECT_TRUE(j["intrinsics"].get<bool>()) << "the CameraInfo next to the image topic was not found";
  const ffi::mapformat::SessionReader session(r.out);
  EXPECT_EQ(session.info().driver, "rosbag");
  ASSERT_TRUE(session.info().camera);
  EXPECT_DOUBLE_EQ(session.info().camera->fx, 500.0);
  EXPECT_EQ(session.info().camera->distortion.size(), 5u);
  // With --encoding png frames are stored losslessly: the first is the bag's first image, pixel for pixel.
  const auto first = *session.frames().begin();
  EXPECT_EQ(first.encoding, "png");
  EXPECT_EQ(first.stamp_ns, 1'000'000'000'000);
  const cv::Mat stored = cv::imdecode(first.data, cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(stored, original, cv::NORM_INF), 0.0);
  // Odometry pose from the quaternion and the twist.
  const auto odom = *session.odometry().begin();
  EXPECT_NEAR(odom.theta, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(odom.v, 0.3);
}

// By default raw images are stored as JPEG (issue 14: a session a robot can afford), close to the original.
TEST(BagImport, RawImagesAreStoredAsJpegByDefault) {
  ffi::test::TempDir dir;
  cv::Mat original;
  const auto r = importBag(dir, bagWith(dir, {}, &original));
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const ffi::mapformat::SessionReader session(r.out);
  const auto first = *session.frames().begin();
  EXPECT_EQ(first.encoding, "jpeg");
  const cv::Mat stored = cv::imdecode(first.data, cv::IMREAD_COLOR);
  ASSERT_EQ(stored.size(), original.size());
  // The synthetic image is noise-like texture (JPEG's hardest case): within 8 grey levels on average.
  EXPECT_LT(cv::norm(stored, original, cv::NORM_L1) / static_cast<double>(original.total() * original.channels()), 8.0)
      << "mean absolute difference per value, in grey levels";
}

TEST(BagImport, RgbIsStoredAsColourAndCompressedImagesKeepTheirBytes) {
  ffi::test::TempDir dir;
  ffi::test::SyntheticBag rgb;
  rgb.encoding = "rgb8";
  cv::Mat original;
  const auto a = importBag(dir, bagWith(dir, rgb, &original), "--encoding png");
  ASSERT_EQ(a.result.exit_code, 0) << a.result.err;
  {
    const ffi::mapformat::SessionReader session(a.out);
    EXPECT_EQ(cv::norm(cv::imdecode((*session.frames().begin()).data, cv::IMREAD_COLOR), original, cv::NORM_INF), 0.0)
        << "rgb8 was not converted to BGR";
  }
  ffi::test::TempDir dir2;
  ffi::test::SyntheticBag jpeg;
  jpeg.encoding = "jpeg";
  const auto bag = bagWith(dir2, jpeg, &original);
  const auto b = runCommand(std::string(FFI_MAP_EXE) + " import-bag " + bag.string() + " -o " + (dir2 / "c.ffisession").string() +
                                " --image-topic /camera/image_raw/compressed --odom-topic /odom",
                            dir2.path());
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const ffi::mapformat::SessionReader session(dir2 / "c.ffisession");
  const auto frame = *session.frames().begin();
  EXPECT_EQ(frame.encoding, "jpeg");
  std::vector<std::uint8_t> expected;
  cv::imencode(".jpg", original, expected);
  EXPECT_EQ(frame.data, expected) << "the JPEG was re-encoded";
  EXPECT_EQ(frame.width, 640);
  ASSERT_TRUE(session.info().camera) << "CameraInfo next to .../image_raw/compressed is /camera/camera_info";
}

TEST(BagImport, AnUnsupportedEncodingIsRefusedByName) {
  ffi::test::TempDir dir;
  ffi::test::SyntheticBag depth;
  depth.encoding = "16UC1";
  expectRefused(importBag(dir, bagWith(dir, depth)), "'16UC1' is not supported");
}

TEST(BagImport, AMissingOrWrongTopicIsRefusedListingTheBagsTopics) {
  ffi::test::TempDir dir;
  ffi::test::SyntheticBag no_camera;
  no_camera.image_topic = false;
  no_camera.focal_px = -1.0;
  const auto r = importBag(dir, bagWith(dir, no_camera));
  expectRefused(r, "no topic /camera/image_raw (--image-topic)");
  EXPECT_NE(r.result.err.find("/odom (nav_msgs/Odometry"), std::string::npos) << r.result.err;
  // The odometry topic given as the camera's.
  ffi::test::TempDir dir2;
  const auto wrong = runCommand(std::string(FFI_MAP_EXE) + " import-bag " + bagWith(dir2, {}).string() + " -o " +
                                    (dir2 / "x.ffisession").string() + " --image-topic /odom --odom-topic /odom",
                                dir2.path());
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("carries nav_msgs/Odometry, not sensor_msgs/Image or sensor_msgs/CompressedImage"), std::string::npos) << wrong.err;
}

TEST(BagImport, AnUncalibratedCameraInfoIsRefused) {
  ffi::test::TempDir dir;
  ffi::test::SyntheticBag zero;
  zero.focal_px = 0.0;
  expectRefused(importBag(dir, bagWith(dir, zero)), "focal length");
}

TEST(BagImport, OdometryThatDoesNotCoverTheImagesIsRefused) {
  ffi::test::TempDir dir;
  ffi::test::SyntheticBag part;
  part.odometry_fraction = 0.3;
  expectRefused(importBag(dir, bagWith(dir, part)), "have no odometry around them");
}

TEST(BagImport, ADamagedTruncatedOrForeignFileIsRefusedAndAnExistingSessionIsKept) {
  ffi::test::TempDir dir;
  const auto good = bagWith(dir, {});
  // Truncated: the first half of a good bag (a recording killed mid-write).
  const auto truncated = dir / "truncated.bag";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expectRefused(importBag(dir, truncated), "not a readable ROS 1 bag");
  // Foreign: a text file.
  const auto text = dir / "notes.bag";
  std::ofstream(text) << "not a bag\n";
  expectRefused(importBag(dir, text), "not a readable ROS 1 bag");
  // Damaged index: the last 4 kB (the chunk and connection records rosbag reads first) overwritten. (A
  // bag has no checksums: damage inside an image's pixels cannot be told from a picture.)
  const auto damaged = dir / "damaged.bag";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t i = bytes.size() - 4096; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xA5);
    std::ofstream(damaged, std::ios::binary) << bytes;
  }
  const auto d = importBag(dir, damaged);
  EXPECT_EQ(d.result.exit_code, 2) << "a bag with its index overwritten: " << d.result.out << d.result.err;
  EXPECT_FALSE(std::filesystem::exists(d.out));
  EXPECT_FALSE(std::filesystem::exists(d.out.string() + ".partial"));
  // An existing session is not overwritten without --force, and stays as it was.
  const auto out = dir / "teach.ffisession";
  std::ofstream(out) << "precious";
  const auto again = importBag(dir, good);
  EXPECT_EQ(again.result.exit_code, 2);
  EXPECT_NE(again.result.err.find("--force"), std::string::npos);
  std::ifstream kept(out);
  std::string content;
  std::getline(kept, content);
  EXPECT_EQ(content, "precious");
  EXPECT_EQ(importBag(dir, good, "--force").result.exit_code, 0);
}

// The round trip of a simulator teach through a bag is in ros_closed_loop_test.cpp: Debian's rosbag
// records a live teach, and the imported bag builds the keyframes of the session ffi-teach recorded.

// Found by fuzzing (scripts/fuzz.sh, bag_import): rosbag allocates whatever a record's length field
// claims, so a 35-byte file made import-bag allocate 4 GB. The record structure is checked first.
TEST(BagImport, LengthFieldsBeyondTheFileAreRefusedBeforeRosbagAllocates) {
  ffi::test::TempDir dir;
  const auto good = bagWith(dir, {});
  EXPECT_GT(ffi::toolkit::checkBagStructure(good).chunks, 0u);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t first = std::string("#ROSBAG V2.0\n").size();
  // The file header record's header length set to 0xFF000000 (4 GB).
  std::string huge = bytes;
  huge[first] = huge[first + 1] = huge[first + 2] = '\0';
  huge[first + 3] = static_cast<char>(0xFF);
  std::ofstream(dir / "huge.bag", std::ios::binary) << huge;
  expectRefused(importBag(dir, dir / "huge.bag"), "byte 13: a record's header of 4278190080 bytes runs past the end of the file");
  // The bag fuzzing found, and a file that is not a bag of format 2.0.
  std::ofstream(dir / "found.bag", std::ios::binary) << std::string("#ROSBAG#ROSBAG V2.0\n\0\0\0\xff\x36\0\0\0\0#\0\0\0\0\0", 35);
  expectRefused(importBag(dir, dir / "found.bag"), "not a readable ROS 1 bag");
  // Cut anywhere, the walk stops with the byte offset instead of reading past the end.
  for (const std::size_t cut : {first + 2, first + 10, bytes.size() - 3}) {
    std::ofstream(dir / "cut.bag", std::ios::binary) << bytes.substr(0, cut);
    try {
      ffi::toolkit::checkBagStructure(dir / "cut.bag");
      ADD_FAILURE() << "a bag cut at byte " << cut << " passed";
    } catch (const ffi::toolkit::BagStructureError& e) {
      EXPECT_NE(std::string(e.what()).find("byte "), std::string::npos) << e.what();
    }
  }
}

TEST(BagImport, OnlyBagFormat20IsImported) {
  ffi::test::TempDir dir;
  std::ofstream(dir / "old.bag", std::ios::binary) << "#ROSBAG V1.2\n" << std::string(64, '\x01');
  expectRefused(importBag(dir, dir / "old.bag"), "bag format 1.2: only format 2.0");
}
