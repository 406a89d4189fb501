#include "ffi/toolkit/map_builder.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/output_path.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/vision/edge_record.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/flow_estimator.hpp"
#include "pose_track.hpp"

namespace ffi::toolkit {

namespace {

using mapformat::CameraFrame;

// A session frame with its features (or the reason it has none).
struct FeaturedFrame {
  CameraFrame frame;
  vision::ImageFeatures features;
  bool usable = false;
  std::string problem;
};

// Extractors shared by the worker jobs: each job borrows one for the duration of a frame.
class ExtractorPool {
 public:
  ExtractorPool(const vision::VisionConfig& config, int size) {
    for (int i = 0; i < size; ++i) free_.push_back(vision::makeExtractor(config));
    identity_ = free_.front()->identity();
  }
  // Blocks until an extractor is free; more frames may be decoding than there are extractors.
  vision::ImageFeatures extract(const cv::Mat& image) {
    std::unique_ptr<vision::FeatureExtractor> extractor;
    {
      std::unique_lock lock(mutex_);
      available_.wait(lock, [this] { return !free_.empty(); });
      extractor = std::move(free_.back());
      free_.pop_back();
    }
    struct GiveBack {
      ExtractorPool& pool;
      std::unique_ptr<vision::FeatureExtractor>& extractor;
      ~GiveBack() {
        {
          std::lock_guard lock(pool.mutex_);
          pool.free_.push_back(std::move(extractor));
        }
        pool.available_.notify_one();
      }
    } give_back{*this, extractor};
    return extractor->detectAndCompute(image);
  }
  const vision::ExtractorIdentity& identity() const { return identity_; }

 private:
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<vision::FeatureExtractor>> free_;
  vision::ExtractorIdentity identity_;
};

FeaturedFrame featurise(CameraFrame frame, ExtractorPool& pool, int min_features) {
  FeaturedFrame out;
  cv::Mat image;
  try {
    image = cv::imdecode(frame.data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  if (image.empty()) {
    out.problem = "cannot decode the " + frame.encoding + " image";
  } else {
    out.features = pool.extract(image);
    if (static_cast<int>(out.features.size()) < min_features) {
      out.problem = "only " + std::to_string(out.features.size()) + " features (too dark, blurred or featureless)";
    } else {
      out.usable = true;
    }
  }
  out.frame = std::move(frame);
  return out;
}

PoseTrack odometryTrack(const mapformat::SessionReader& session) {
  PoseTrack track;
  for (const auto& o : session.odometry()) track.add(o.stamp_ns, {o.x, o.y, o.theta});
  track.sort();
  return track;
}

PoseTrack groundTruthTrack(const mapformat::SessionReader& session) {
  PoseTrack track;
  for (const auto& g : session.groundTruth()) track.add(g.stamp_ns, {g.x, g.y, g.theta});
  track.sort();
  return track;
}

std::string uniqueSegmentName(const mapformat::MapStore& map, const std::string& wanted) {
  if (!map.segment(wanted)) return wanted;
  for (int i = 2;; ++i) {
    const std::string name = wanted + "-" + std::to_string(i);
    if (!map.segment(name)) return name;
  }
}

// Builds one segment from one session.
class SegmentBuilder {
 public:
  SegmentBuilder(const MapBuildConfig& config, ExtractorPool& pool, const vision::FlowEstimator& estimator,
                 mapformat::MapStore& map, const MapBuilder::ProgressCallback& progress)
      : config_(config), pool_(pool), estimator_(estimator), map_(map), progress_(progress), selector_(config.keyframes) {}

  SegmentBuildReport build(const std::filesystem::path& session_path) {
    mapformat::SessionReader session(session_path);
    report_ = {};
    report_.session_path = session_path.string();
    const auto counts = session.counts();
    report_.frames = static_cast<int>(counts.frames);
    if (counts.frames == 0) throw BuildError(session_path.string() + ": the session has no camera frames; record it again");
    odometry_ = odometryTrack(session);
    ground_truth_ = groundTruthTrack(session);
    if (odometry_.empty()) report_.warnings.push_back("no odometry: keyframe poses are all zero");

    report_.segment_name = uniqueSegmentName(map_, session_path.stem().string());
    segment_id_ = map_.addSegment({0, report_.segment_name, session.info().session_id, ""});

    // Frames are featurised `workers` at a time, in order.
    std::deque<std::future<FeaturedFrame>> in_flight;
    auto frames = session.frames();
    auto it = frames.begin();
    const auto window = static_cast<std::size_t>(2 * config_.workers);
    int index = 0;
    while (true) {
      while (in_flight.size() < window && it != frames.end()) {
        in_flight.push_back(std::async(std::launch::async, featurise, *it, std::ref(pool_), config_.min_features));
        ++it;
      }
      if (in_flight.empty()) break;
      FeaturedFrame next = in_flight.front().get();
      in_flight.pop_front();
      consider(std::move(next));
      if (progress_) progress_({report_.session_path, ++index, report_.frames, report_.keyframes});
    }
    finish();
    if (report_.keyframes == 0) {
      throw BuildError(session_path.string() + ": no usable frames (" + std::to_string(report_.unusable_frames) + " of " +
                       std::to_string(report_.frames) + " unusable); check exposure and the camera");
    }
    summarise();
    return report_;
  }

 private:
  struct Candidate {
    FeaturedFrame frame;
    vision::PairFlow flow;  // f(frame | current keyframe)
  };

  void consider(FeaturedFrame f) {
    if (!f.usable) {
      ++report_.unusable_frames;
      if (report_.unusable_frames <= 5) {
        report_.warnings.push_back("frame " + std::to_string(f.frame.id) + " unusable: " + f.problem);
      }
      return;
    }
    if (last_stamp_ && f.frame.stamp_ns - *last_stamp_ > static_cast<std::int64_t>(config_.max_gap_s * 1e9)) {
      std::ostringstream text;
      text << "gap of " << (f.frame.stamp_ns - *last_stamp_) / 1e9 << " s before frame " << f.frame.id;
      report_.warnings.push_back(text.str());
    }
    last_stamp_ = f.frame.stamp_ns;
    if (!keyframe_) {
      addKeyframe(Candidate{std::move(f), {}}, false);
      return;
    }
    Candidate candidate{std::move(f), {}};
    candidate.flow = estimator_.estimate(candidate.frame.features, keyframe_->features);
    const bool previous_is_keyframe = !previous_;
    switch (selector_.consider(toMatch(candidate.flow), previous_is_keyframe)) {
      case SelectionAction::Skip:
        previous_ = std::move(candidate);
        break;
      case SelectionAction::MakeKeyframe:
        addKeyframe(std::move(candidate), true);
        break;
      case SelectionAction::PromotePreviousAndRetry: {
        addKeyframe(std::move(*previous_), true);
        candidate.flow = estimator_.estimate(candidate.frame.features, keyframe_->features);
        const auto again = selector_.consider(toMatch(candidate.flow), true);
        if (again == SelectionAction::Skip) {
          previous_ = std::move(candidate);
        } else {
          if (again == SelectionAction::MakeKeyframeAfterGap) noteGap(candidate);
          addKeyframe(std::move(candidate), true);
        }
        break;
      }
      case SelectionAction::MakeKeyframeAfterGap:
        noteGap(candidate);
        addKeyframe(std::move(candidate), true);
        break;
    }
  }

  static mapformat::DescriptorEncoding storedDescriptorEncoding(StoredDescriptors d) {
    switch (d) {
      case StoredDescriptors::Float32: return mapformat::DescriptorEncoding::Float32;
      case StoredDescriptors::Int8: return mapformat::DescriptorEncoding::Int8;
      case StoredDescriptors::Float16: break;
    }
    return mapformat::DescriptorEncoding::Float16;
  }

  // The keyframe's image as build.image_encoding says: the session's bytes where they already have that
  // encoding (no second JPEG generation), else decoded and encoded again.
  void storeImage(const mapformat::CameraFrame& frame, mapformat::Keyframe& kf) const {
    const bool as_is = config_.image_encoding == KeyframeImageEncoding::Source ||
                       (config_.image_encoding == KeyframeImageEncoding::Jpeg && frame.encoding == "jpeg") ||
                       (config_.image_encoding == KeyframeImageEncoding::Png && frame.encoding == "png");
    if (as_is) {
      kf.image_encoding = frame.encoding;
      kf.image = frame.data;
      return;
    }
    const cv::Mat image = cv::imdecode(frame.data, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw BuildError("frame " + std::to_string(frame.id) + ": its " + frame.encoding + " image cannot be decoded");
    const bool jpeg = config_.image_encoding == KeyframeImageEncoding::Jpeg;
    cv::imencode(jpeg ? ".jpg" : ".png", image, kf.image,
                 jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, config_.image_quality} : std::vector<int>{});
    kf.image_encoding = jpeg ? "jpeg" : "png";
  }

  static FrameMatch toMatch(const vision::PairFlow& p) {
    return {p.flow.valid, p.flow.inliers, p.flow.mean_displacement, p.value};
  }

  void noteGap(const Candidate& c) {
    ++report_.gaps;
    report_.warnings.push_back("no overlap between frame " + std::to_string(c.frame.frame.id) +
                               " and the previous keyframe (" + std::to_string(c.flow.flow.inliers) +
                               " inliers): the segment has a gap there");
  }

  void finish() {
    if (previous_) addKeyframe(std::move(*previous_), true);  // the taught end is always a keyframe
  }

  void addKeyframe(Candidate c, bool with_edge) {
    mapformat::Keyframe kf;
    kf.header.segment_id = segment_id_;
    kf.header.seq = report_.keyframes;
    kf.header.stamp_ns = c.frame.frame.stamp_ns;
    kf.header.image_width = c.frame.frame.width;
    kf.header.image_height = c.frame.frame.height;
    kf.header.odom = odometry_.at(c.frame.frame.stamp_ns).value_or(mapformat::Pose2D{});
    kf.header.ground_truth = ground_truth_.at(c.frame.frame.stamp_ns);
    kf.features = vision::toFeatureSet(c.frame.features, storedDescriptorEncoding(config_.descriptors));
    if (config_.store_images) storeImage(c.frame.frame, kf);
    const std::int64_t id = map_.addKeyframe(kf);
    if (with_edge && keyframe_id_) {
      const auto& f = c.flow.flow;
      map_.addEdge(vision::edgeFromFlow(c.flow, estimator_.config().statistic, mapformat::EdgeKind::Temporal, *keyframe_id_, id));
      if (f.valid) {
        flows_.push_back(std::abs(c.flow.value));
        inliers_.push_back(f.inliers);
      }
    }
    poses_.push_back(kf.header.odom);
    keyframe_id_ = id;
    keyframe_ = std::move(c.frame);
    previous_.reset();
    ++report_.keyframes;
  }

  void summarise() {
    for (std::size_t i = 1; i < poses_.size(); ++i) {
      report_.length_m += std::hypot(poses_[i].x - poses_[i - 1].x, poses_[i].y - poses_[i - 1].y);
    }
    if (poses_.size() > 1) report_.mean_spacing_m = report_.length_m / static_cast<double>(poses_.size() - 1);
    if (!flows_.empty()) {
      report_.mean_abs_flow_px = std::accumulate(flows_.begin(), flows_.end(), 0.0) / static_cast<double>(flows_.size());
      report_.max_abs_flow_px = *std::max_element(flows_.begin(), flows_.end());
      report_.mean_inliers = std::accumulate(inliers_.begin(), inliers_.end(), 0.0) / static_cast<double>(inliers_.size());
    }
    if (report_.unusable_frames > 5) {
      report_.warnings.push_back(std::to_string(report_.unusable_frames - 5) + " more unusable frames");
    }
  }

  const MapBuildConfig& config_;
  ExtractorPool& pool_;
  const vision::FlowEstimator& estimator_;
  mapformat::MapStore& map_;
  const MapBuilder::ProgressCallback& progress_;
  KeyframeSelector selector_;
  SegmentBuildReport report_;
  PoseTrack odometry_, ground_truth_;
  std::int64_t segment_id_ = 0;
  std::optional<std::int64_t> keyframe_id_;
  std::optional<FeaturedFrame> keyframe_;
  std::optional<Candidate> previous_;
  std::optional<mapformat::Nanoseconds> last_stamp_;
  std::vector<mapformat::Pose2D> poses_;
  std::vector<double> flows_, inliers_;
};

std::string yamlText(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

}  // namespace

int MapBuildReport::keyframes() const {
  int n = 0;
  for (const auto& s : segments) n += s.keyframes;
  return n;
}

MapBuilder::MapBuilder(MapBuildConfig config, ProgressCallback progress)
    : config_(std::move(config)), progress_(std::move(progress)) {}

MapBuildReport MapBuilder::build(const std::vector<std::filesystem::path>& sessions, const std::filesystem::path& output,
                                 bool overwrite) const {
  if (sessions.empty()) throw BuildError("no sessions given");
  for (const auto& session : sessions) {
    if (mapformat::sameFile(session, output)) {
      throw BuildError(output.string() + ": is also an input session; the map must not replace its own recording (choose another output path)");
    }
  }
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && !overwrite) {
    throw BuildError(output.string() + ": already exists; refusing to overwrite a map (choose another path or pass --force)");
  }
  // Read every session's identity first, so a bad input fails before any work.
  std::vector<mapformat::SessionInfo> infos;
  for (const auto& path : sessions) infos.push_back(mapformat::SessionReader(path).info());

  MapBuildConfig config = config_;
  if (config.workers > 1) config.vision.xfeat.threads = std::max(1, config.vision.xfeat.threads / config.workers);
  ExtractorPool pool(config.vision, config.workers);
  const vision::FlowEstimator estimator(config.vision.estimator);

  mapformat::MapInfo info;
  const auto& id = pool.identity();
  info.features = {id.name, id.model_sha256, id.input_size.width, id.input_size.height, id.keypoint_budget};
  info.camera = infos.front().camera;
  info.build_parameters_yaml = yamlText(toYaml(config_));
  for (const auto& s : infos) info.source_sessions.push_back(s.session_id);

  const std::filesystem::path partial = output.string() + ".partial";
  MapBuildReport report;
  report.output = output;
  report.backend = id.name;
  try {
    auto map = mapformat::MapStore::create(partial, info, /*overwrite=*/true);
    map.transaction([&] {
      for (const auto& path : sessions) {
        SegmentBuilder segment(config, pool, estimator, map, progress_);
        report.segments.push_back(segment.build(path));
      }
      nlohmann::json parameters;
      for (const auto& path : sessions) parameters["sessions"].push_back(path.string());
      parameters["output"] = output.string();
      map.appendHistory({0, "", "build", parameters.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), ""});
    });
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(partial.string() + suffix, ec);
    throw;
  }
  std::filesystem::rename(partial, output);
  return report;
}

}  // namespace ffi::toolkit
