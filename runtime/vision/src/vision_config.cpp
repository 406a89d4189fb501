#include "ffi/vision/vision_config.hpp"

#include <map>

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

namespace {

const std::map<std::string, Backend> kBackends{{"auto", Backend::Auto}, {"xfeat", Backend::XFeat}, {"orb", Backend::Orb}};
const std::map<std::string, FitMode> kFits{{"letterbox", FitMode::Letterbox}, {"stretch", FitMode::Stretch}, {"tiles", FitMode::Tiles}};
const std::map<std::string, GeometricModel> kModels{
    {"fundamental", GeometricModel::Fundamental}, {"homography", GeometricModel::Homography}, {"none", GeometricModel::None}};
const std::map<std::string, RansacMethod> kMethods{{"ransac", RansacMethod::Ransac}, {"usac", RansacMethod::Usac}};
const std::map<std::string, FlowStatistic> kStatistics{
    {"mean", FlowStatistic::Mean}, {"median", FlowStatistic::Median}, {"mode", FlowStatistic::Mode}};

}  // namespace

VisionConfig visionConfigFromYaml(config::YamlSection s) {
  VisionConfig c;
  s.readEnum("backend", c.backend, kBackends);
  {
    auto x = s.child("xfeat");
    x.read("model_path", c.xfeat.model_path).read("top_k", c.xfeat.top_k);
    x.read("detection_threshold", c.xfeat.detection_threshold).read("nms_size", c.xfeat.nms_size);
    x.read("threads", c.xfeat.threads).readEnum("fit", c.xfeat.fit, kFits);
    x.read("padding_margin_px", c.xfeat.padding_margin_px);
    x.finish();
  }
  {
    auto o = s.child("orb");
    o.read("max_features", c.orb.max_features).read("scale_factor", c.orb.scale_factor).read("levels", c.orb.levels);
    o.read("edge_threshold", c.orb.edge_threshold).read("fast_threshold", c.orb.fast_threshold);
    o.finish();
  }
  {
    auto m = s.child("matcher");
    m.read("min_cosine", c.estimator.matcher.min_cosine).read("max_hamming", c.estimator.matcher.max_hamming);
    m.finish();
  }
  {
    auto v = s.child("verifier");
    v.readEnum("model", c.estimator.verifier.model, kModels);
    v.readEnum("method", c.estimator.verifier.method, kMethods);
    v.read("ransac_threshold_px", c.estimator.verifier.ransac_threshold_px);
    v.read("confidence", c.estimator.verifier.confidence).read("max_iterations", c.estimator.verifier.max_iterations);
    v.finish();
  }
  {
    auto f = s.child("flow");
    f.read("histogram_bin_px", c.estimator.flow.histogram_bin_px).read("mode_window_px", c.estimator.flow.mode_window_px);
    f.read("min_inliers", c.estimator.flow.min_inliers).readEnum("statistic", c.estimator.statistic, kStatistics);
    f.finish();
  }
  s.finish();
  return c;
}

YAML::Node toYaml(const VisionConfig& c) {
  YAML::Node n;
  n["backend"] = config::enumName(c.backend, kBackends);
  n["xfeat"]["model_path"] = c.xfeat.model_path;
  n["xfeat"]["top_k"] = c.xfeat.top_k;
  n["xfeat"]["detection_threshold"] = config::shortDecimal(c.xfeat.detection_threshold);
  n["xfeat"]["nms_size"] = c.xfeat.nms_size;
  n["xfeat"]["threads"] = c.xfeat.threads;
  n["xfeat"]["fit"] = config::enumName(c.xfeat.fit, kFits);
  n["xfeat"]["padding_margin_px"] = c.xfeat.padding_margin_px;
  n["orb"]["max_features"] = c.orb.max_features;
  n["orb"]["scale_factor"] = config::shortDecimal(c.orb.scale_factor);
  n["orb"]["levels"] = c.orb.levels;
  n["orb"]["edge_threshold"] = c.orb.edge_threshold;
  n["orb"]["fast_threshold"] = c.orb.fast_threshold;
  n["matcher"]["min_cosine"] = config::shortDecimal(c.estimator.matcher.min_cosine);
  n["matcher"]["max_hamming"] = c.estimator.matcher.max_hamming;
  n["verifier"]["model"] = config::enumName(c.estimator.verifier.model, kModels);
  n["verifier"]["method"] = config::enumName(c.estimator.verifier.method, kMethods);
  n["verifier"]["ransac_threshold_px"] = c.estimator.verifier.ransac_threshold_px;
  n["verifier"]["confidence"] = c.estimator.verifier.confidence;
  n["verifier"]["max_iterations"] = c.estimator.verifier.max_iterations;
  n["flow"]["histogram_bin_px"] = c.estimator.flow.histogram_bin_px;
  n["flow"]["mode_window_px"] = c.estimator.flow.mode_window_px;
  n["flow"]["min_inliers"] = c.estimator.flow.min_inliers;
  n["flow"]["statistic"] = config::enumName(c.estimator.statistic, kStatistics);
  return n;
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
