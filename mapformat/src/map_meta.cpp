#include "map_meta.hpp"

#include <nlohmann/json.hpp>

#include "ffi/mapformat/file_kind.hpp"

namespace ffi::mapformat::detail {

MetaValues mapInfoToMeta(const MapInfo& info) {
  MetaValues meta{{"file_kind", "map"},
                  {"schema_version", std::to_string(kMapSchemaVersion)},
                  {"software_version", info.software_version},
                  {"map_id", info.map_id},
                  {"created_utc", info.created_utc},
                  {"feature_backend", info.features.name},
                  {"feature_model_sha256", info.features.model_sha256},
                  {"feature_input_width", std::to_string(info.features.input_width)},
                  {"feature_input_height", std::to_string(info.features.input_height)},
                  {"feature_keypoint_budget", std::to_string(info.features.keypoint_budget)},
                  {"build_parameters", info.build_parameters_yaml},
                  {"source_sessions", nlohmann::json(info.source_sessions).dump()}};
  if (info.camera) meta["camera_intrinsics"] = intrinsicsToJson(*info.camera);
  return meta;
}

MapInfo mapInfoFromMeta(const Database& db, const MetaValues& meta) {
  const auto get = [&](const char* key) {
    const auto it = meta.find(key);
    return it == meta.end() ? std::string() : it->second;
  };
  MapInfo info;
  info.schema_version = requireIntMeta(db, meta, "schema_version");
  info.map_id = requireMeta(db, meta, "map_id");
  info.software_version = get("software_version");
  info.created_utc = get("created_utc");
  info.features.name = get("feature_backend");
  info.features.model_sha256 = get("feature_model_sha256");
  info.features.input_width = requireIntMeta(db, meta, "feature_input_width");
  info.features.input_height = requireIntMeta(db, meta, "feature_input_height");
  info.features.keypoint_budget = requireIntMeta(db, meta, "feature_keypoint_budget");
  info.build_parameters_yaml = get("build_parameters");
  if (const auto camera = get("camera_intrinsics"); !camera.empty()) info.camera = intrinsicsFromJson(db, camera);
  try {
    const auto sessions = get("source_sessions");
    if (!sessions.empty()) info.source_sessions = nlohmann::json::parse(sessions).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw MapFormatError(ErrorKind::BadValue, db.path(), std::string("meta 'source_sessions' is not a JSON list of strings: ") + e.what());
  }
  return info;
}

}  // namespace ffi::mapformat::detail
