#include "ffi/vision/vision_config.hpp"

#include <map>
#include <sstream>

#include "ffi/config/field_table.hpp"

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

namespace {

const std::map<std::string, Backend> kBackends{{"auto", Backend::Auto}, {"xfeat", Backend::XFeat}, {"orb", Backend::Orb}};
const std::map<std::string, XFeatEngine> kEngines{{"auto", XFeatEngine::Auto}, {"onednn", XFeatEngine::OneDnn}, {"opencv", XFeatEngine::OpenCv}};
const std::map<std::string, FitMode> kFits{{"letterbox", FitMode::Letterbox}, {"stretch", FitMode::Stretch}, {"tiles", FitMode::Tiles}};
const std::map<std::string, GeometricModel> kModels{
    {"fundamental", GeometricModel::Fundamental}, {"homography", GeometricModel::Homography}, {"shift_scale", GeometricModel::ShiftScale},
    {"none", GeometricModel::None}};
const std::map<std::string, RansacMethod> kMethods{
    {"ransac", RansacMethod::Ransac}, {"usac", RansacMethod::Usac}, {"bailout", RansacMethod::Bailout}};
const std::map<std::string, FlowStatistic> kStatistics{
    {"mean", FlowStatistic::Mean}, {"median", FlowStatistic::Median}, {"mode", FlowStatistic::Mode}};

using config::enumMember;
using config::FieldTable;

const FieldTable<VisionConfig> kTop{
    {"backend", enumMember(&VisionConfig::backend, kBackends), "", 0, 0, "XFeat, ORB, or auto (XFeat when its model file is found, else ORB)"},
};
const FieldTable<XFeatConfig> kXFeat{
    {"model_path", &XFeatConfig::model_path, "path", 0, 0,
     "ONNX model; empty: `$FFI_XFEAT_MODEL`, then `$FFI_SHARED_DIR/models/xfeat_480x640.onnx`, then the configured shared folder"},
    {"top_k", &XFeatConfig::top_k, "keypoints", 1, 20000, "keypoint budget per image"},
    {"detection_threshold", &XFeatConfig::detection_threshold, "probability", 0, 1, "minimum keypoint probability after the softmax (reference value)"},
    {"nms_size", &XFeatConfig::nms_size, "px", 1, 31, "side of the non-maximum-suppression window (odd)"},
    {"threads", &XFeatConfig::threads, "threads", 1, 256, "threads for the network (divided among `build.workers` when building)"},
    {"fit", enumMember(&XFeatConfig::fit, kFits), "", 0, 0,
     "how images other than 640x480 reach the network: `letterbox` (keep aspect ratio, pad), `stretch`, `tiles` (wide images as overlapping "
     "full-resolution tiles, one network run each)"},
    {"padding_margin_px", &XFeatConfig::padding_margin_px, "px", 0, 100,
     "keypoints this close to letterbox padding are dropped (they would sit at the same place in every image)"},
    {"unfold_as_convolution", &XFeatConfig::unfold_as_convolution, "", 0, 0,
     "run the export's 8x8 unfold (847 slice, transpose, concat and constant nodes) as one strided one-hot convolution: the same outputs "
     "(checked on a probe image at load, else the graph runs as it is), 27.4 instead of 34.6 ms per forward pass on 2 cores "
     "(docs/vision.md)"},
    {"engine", enumMember(&XFeatConfig::engine, kEngines), "", 0, 0,
     "which library runs the network: `onednn` (Debian's libdnnl; 10.5 instead of 22.1 ms per forward pass on 2 cores, docs/vision.md), "
     "`opencv` (OpenCV's DNN), or `auto` (oneDNN where this build has it and its outputs agree with OpenCV's on a probe image at load, "
     "else OpenCV; `onednn` makes that an error)"},
};
const FieldTable<OrbConfig> kOrb{
    {"max_features", &OrbConfig::max_features, "keypoints", 1, 100000, "ORB keypoint budget"},
    {"scale_factor", &OrbConfig::scale_factor, "", 1.01, 4, "pyramid decimation ratio"},
    {"levels", &OrbConfig::levels, "", 1, 32, "pyramid levels"},
    {"edge_threshold", &OrbConfig::edge_threshold, "px", 1, 200, "border without features"},
    {"fast_threshold", &OrbConfig::fast_threshold, "grey levels", 1, 255, "FAST corner threshold"},
};
const FieldTable<MatcherConfig> kMatcher{
    {"min_cosine", &MatcherConfig::min_cosine, "", -1, 1,
     "float descriptors: mutual nearest neighbours must be more similar than this (XFeat's reference: 0.82; 0.75 keeps more true matches "
     "across seasons, see docs/vision.md)"},
    {"max_hamming", &MatcherConfig::max_hamming, "bits", 0, 512, "binary descriptors: largest Hamming distance of a match"},
};
const FieldTable<VerifierConfig> kVerifier{
    {"model", enumMember(&VerifierConfig::model, kModels), "", 0, 0,
     "RANSAC model: `fundamental` (epipolar), `homography`, `shift_scale` (u_r = s u_q + t, a level ground camera: 2 matches per "
     "hypothesis, docs/vision.md); `none` keeps all mutual matches"},
    {"method", enumMember(&VerifierConfig::method, kMethods), "", 0, 0,
     "`bailout` (the default): the classic RANSAC's consensus with its own seven-point solver and scoring that drops a clearly worse "
     "hypothesis early, 0.8 ms instead of 9.3 ms at 40 % inliers, as accurate on the Michigan pairs over 8 keypoint orders (85.6 % "
     "against 85.4 %; fundamental matrix only, a homography uses `ransac`; docs/vision.md); `ransac`: OpenCV's classic RANSAC; "
     "`usac`: OpenCV's USAC_FAST, 4.2 ms instead of 43 ms at 40 % inliers but about a third more inliers on wrong pairs too"},
    {"ransac_threshold_px", &VerifierConfig::ransac_threshold_px, "px", 0.1, 100, "largest epipolar / reprojection distance of an inlier"},
    {"confidence", &VerifierConfig::confidence, "", 0.5, 0.999999, "RANSAC confidence"},
    {"max_iterations", &VerifierConfig::max_iterations, "draws", 1, 1000000, "RANSAC draws at most (adaptive stopping ends sooner on clean pairs); 500: as accurate on the Michigan seasonal pairs as 2000, fewer false inliers, a quarter of the time at 40 % inliers (docs/vision.md)"},
    {"bailout_sigmas", &VerifierConfig::bailout_sigmas, "sigmas", 0, 10,
     "method `bailout`: a hypothesis this many standard deviations below the best one's inlier rate is dropped before it is scored on "
     "every match; 0: only when the matches left could not lift it above the best"},
    {"shift_scale_threshold_px", &VerifierConfig::shift_scale_threshold_px, "px", 0.1, 100,
     "shift-scale consensus: largest distance of an inlier from the point the model predicts (it also absorbs parallax)"},
    {"shift_scale_min_scale", &VerifierConfig::shift_scale_min_scale, "", 0.1, 1,
     "shift-scale consensus: hypotheses scaling by less than this or more than its inverse are not scored"},
    {"shift_scale_prefilter", &VerifierConfig::shift_scale_prefilter, "", 0, 0,
     "fundamental / homography: fit only the matches of the shift-scale consensus (fewer outliers, so RANSAC stops early)"},
};
const FieldTable<FlowConfig> kFlow{
    {"histogram_bin_px", &FlowConfig::histogram_bin_px, "px", 0.1, 100, "bin width of the displacement histogram (mode)"},
    {"mode_window_px", &FlowConfig::mode_window_px, "px", 0.1, 200,
     "the mode is the mean of the displacements within this distance of the peak bin's centre"},
    {"min_inliers", &FlowConfig::min_inliers, "matches", 1, 10000, "fewer verified matches: no flow"},
};
// `flow.statistic` lives in the estimator's config, next to the flow's.
const FieldTable<FlowEstimatorConfig> kFlowStatistic{
    {"statistic", enumMember(&FlowEstimatorConfig::statistic, kStatistics), "", 0, 0,
     "what is reported as \"the\" flow: `mean` (the paper's definition), `median` or `mode` (default: most robust, see docs/vision.md)"},
};

// Every section of `vision:` with its struct and table, in file order.
template <class Config, class Visitor>
void forEachSection(Config& c, Visitor&& visit) {
  visit("", c, kTop);
  visit("xfeat", c.xfeat, kXFeat);
  visit("orb", c.orb, kOrb);
  visit("matcher", c.estimator.matcher, kMatcher);
  visit("verifier", c.estimator.verifier, kVerifier);
  visit("flow", c.estimator.flow, kFlow);
  visit("flow", c.estimator, kFlowStatistic);
}

std::string prefixed(const std::string& section) { return section.empty() ? "vision" : "vision." + section; }

}  // namespace

VisionConfig visionConfigFromYaml(config::YamlSection s) {
  VisionConfig c;
  std::map<std::string, config::YamlSection> children;  // a section read by two tables is finished once
  forEachSection(c, [&](const std::string& name, auto& part, const auto& table) {
    if (name.empty()) {
      config::readFields(s, part, table);
      return;
    }
    auto it = children.find(name);
    if (it == children.end()) it = children.emplace(name, s.child(name)).first;
    config::readFields(it->second, part, table);
  });
  for (auto& [name, child] : children) child.finish();
  s.finish();
  validate(c);  // a value outside its range is refused where it is read
  return c;
}

YAML::Node toYaml(const VisionConfig& c) {
  YAML::Node n(YAML::NodeType::Map);  // a map from the start, so that the copies writeFields gets share it
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) { config::writeFields(name.empty() ? n : n[name], part, table); });
  return n;
}

void validate(const VisionConfig& c) {
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) { config::validateFields(part, table, prefixed(name)); });
  if (c.xfeat.nms_size % 2 == 0) {
    throw config::ConfigError("vision.xfeat.nms_size = " + std::to_string(c.xfeat.nms_size) + " is even; the window needs a centre: use an odd size");
  }
}

std::string visionConfigMarkdown() {
  const VisionConfig defaults;
  std::ostringstream out;
  forEachSection(defaults, [&](const std::string& name, const auto& part, const auto& table) { out << config::markdownRows(part, table, prefixed(name)); });
  return out.str();
}

Backend resolvedBackend(const VisionConfig& config) {
  if (config.backend != Backend::Auto) return config.backend;
  std::error_code ec;
  return std::filesystem::is_regular_file(resolveXFeatModelPath(config.xfeat.model_path), ec) ? Backend::XFeat : Backend::Orb;
}

std::unique_ptr<FeatureExtractor> makeExtractor(const VisionConfig& config) {
  if (resolvedBackend(config) == Backend::XFeat) return std::make_unique<XFeatExtractor>(config.xfeat);
  return std::make_unique<OrbExtractor>(config.orb);
}

const char* toString(Backend backend) {
  switch (backend) {
    case Backend::Auto: return "auto";
    case Backend::XFeat: return "xfeat";
    case Backend::Orb: return "orb";
  }
  return "auto";
}

}  // namespace ffi::vision
