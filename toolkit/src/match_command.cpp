#include "match_command.hpp"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_support.hpp"
#include "pairs_file.hpp"
#include "ffi/vision/vision_error.hpp"
#include "match_drawing.hpp"

namespace ffi::toolkit {

namespace {

struct MatchOptions {
  std::string reference, query, pairs_file, draw;
  bool json = false;
  VisionOptions vision;
};

cv::Mat readImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path + ": cannot read the image (no such file)");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  if (image.empty()) throw std::runtime_error(path + ": cannot read the image (missing, not an image, or unsupported format)");
  return image;
}

nlohmann::json toJson(const std::string& ref, const std::string& query, const vision::PairFlow& r,
                      std::size_t ref_features, std::size_t query_features) {
  nlohmann::json j;
  j["ref"] = ref;
  j["query"] = query;
  j["flow"] = r.flow.valid ? nlohmann::json(r.value) : nlohmann::json(nullptr);
  j["flow_mean"] = r.flow.valid ? nlohmann::json(r.flow.mean) : nlohmann::json(nullptr);
  j["flow_median"] = r.flow.valid ? nlohmann::json(r.flow.median) : nlohmann::json(nullptr);
  j["flow_mode"] = r.flow.valid ? nlohmann::json(r.flow.mode) : nlohmann::json(nullptr);
  j["scale_ratio"] = r.flow.valid ? nlohmann::json(r.flow.scale_ratio) : nlohmann::json(nullptr);
  j["matches"] = r.flow.matches;
  j["inliers"] = r.flow.inliers;
  j["ref_features"] = ref_features;
  j["query_features"] = query_features;
  return j;
}

void printHuman(const std::string& ref, const std::string& query, const vision::PairFlow& r, std::size_t nr,
                std::size_t nq) {
  std::cout << "f(" << query << " | " << ref << ") = ";
  if (r.flow.valid) {
    std::printf("%.2f px   (mean %.2f, median %.2f, mode %.2f; scale ratio %.3f)\n", r.value, r.flow.mean,
                r.flow.median, r.flow.mode, r.flow.scale_ratio);
  } else {
    std::cout << "none (too few verified matches)\n";
  }
  std::cout << "features: " << nr << " (ref), " << nq << " (query); mutual matches: " << r.flow.matches
            << "; inliers: " << r.flow.inliers << "\n";
  std::cout << "sign: f > 0 means the reference view lies to the left of the query view\n";
}

int runPairs(const MatchOptions& o, vision::FeatureExtractor& extractor, const vision::FlowEstimator& estimator) {
  std::ifstream in(o.pairs_file);
  if (!in) throw CommandFailure(kExitError, o.pairs_file + ": cannot read the pairs file");
  int failures = 0;
  // Consecutive lines often share an image: keep the last few extractions.
  std::vector<std::pair<std::string, std::shared_ptr<const vision::ImageFeatures>>> cache;
  const auto featuresOf = [&](const std::string& path) {
    for (const auto& [p, f] : cache) {
      if (p == path) return f;
    }
    if (cache.size() >= 16) cache.erase(cache.begin());
    cache.emplace_back(path, std::make_shared<const vision::ImageFeatures>(extractor.detectAndCompute(readImage(path))));
    return cache.back().second;
  };
  for (const PairLine& pair : readPairLines(in, o.pairs_file)) {
    const std::string& ref = pair.reference;
    const std::string& query = pair.query;
    nlohmann::json j;
    try {
      if (!pair.error.empty()) throw std::runtime_error(pair.error);
      const auto fr = featuresOf(ref);
      const auto fq = featuresOf(query);
      const auto result = estimator.estimate(*fq, *fr);
      j = toJson(ref, query, result, fr->size(), fq->size());
    } catch (const std::exception& e) {
      ++failures;
      j = {{"ref", ref}, {"query", query}, {"flow", nullptr}, {"inliers", 0}, {"error", e.what()}};
    }
    if (o.json) {
      std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n" << std::flush;
    } else if (j.contains("error")) {
      std::cout << ref << " " << query << " error: " << j["error"].get<std::string>() << "\n";
    } else {
      std::cout << ref << " " << query << " flow " << (j["flow"].is_null() ? "none" : std::to_string(j["flow"].get<double>()))
                << " inliers " << j["inliers"] << "\n";
    }
  }
  if (failures) std::cerr << "ffi-map match: " << failures << " pair(s) could not be matched (see the \"error\" fields)\n";
  return failures ? kExitVerdict : kExitOk;
}

int runMatch(const MatchOptions& o) {
  const vision::VisionConfig config = o.vision.load();
  std::unique_ptr<vision::FeatureExtractor> extractor;
  try {
    extractor = vision::makeExtractor(config);
  } catch (const vision::VisionError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  if (!o.json) std::cerr << "features: " << extractor->identity().name << "\n";
  const vision::FlowEstimator estimator(config.estimator);
  if (!o.pairs_file.empty()) return runPairs(o, *extractor, estimator);

  if (o.reference.empty() || o.query.empty()) throw CommandFailure(kExitError, "give REF and QUERY images, or --pairs FILE");
  cv::Mat ref, query;
  try {
    ref = readImage(o.reference);
    query = readImage(o.query);
  } catch (const std::exception& e) {
    throw CommandFailure(kExitError, e.what());
  }
  const auto fr = extractor->detectAndCompute(ref);
  const auto fq = extractor->detectAndCompute(query);
  const auto result = estimator.estimate(fq, fr);
  if (o.json) {
    auto j = toJson(o.reference, o.query, result, fr.size(), fq.size());
    j["backend"] = extractor->identity().name;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    printHuman(o.reference, o.query, result, fr.size(), fq.size());
  }
  if (!o.draw.empty()) {
    const cv::Mat picture = drawMatches(ref, fr, query, fq, result);
    if (!cv::imwrite(o.draw, picture)) throw CommandFailure(kExitError, o.draw + ": cannot write the picture");
    if (!o.json) std::cout << "wrote " << o.draw << "\n";
  }
  return kExitOk;
}

}  // namespace

void addMatchCommand(CLI::App& app) {
  auto options = std::make_shared<MatchOptions>();
  CLI::App* cmd = app.add_subcommand("match", "Feature flow f(QUERY|REF) between two images, or between many pairs");
  cmd->add_option("ref", options->reference, "reference image (the map keyframe's view)");
  cmd->add_option("query", options->query, "query image (the live view)");
  cmd->add_option("--pairs", options->pairs_file, "file with one 'REF QUERY' pair of image paths per line")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", options->json, "print JSON (with --pairs: one object per line)");
  cmd->add_option("--draw", options->draw, "write the two images side by side with the inlier matches (PNG)");
  options->vision.add(*cmd);
  cmd->callback([options] {
    const int code = runMatch(*options);
    if (code != kExitOk) throw CommandFailure(code, "");
  });
}

}  // namespace ffi::toolkit
