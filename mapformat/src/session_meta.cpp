#include "session_meta.hpp"

#include "ffi/mapformat/file_kind.hpp"

namespace ffi::mapformat::detail {

MetaValues sessionInfoToMeta(const SessionInfo& info) {
  MetaValues meta{{"file_kind", "session"},
                  {"schema_version", std::to_string(kSessionSchemaVersion)},
                  {"software_version", info.software_version},
                  {"session_id", info.session_id},
                  {"created_utc", info.created_utc},
                  {"robot", info.robot},
                  {"driver", info.driver},
                  {"sensor_mounts", info.sensor_mounts_json.empty() ? "{}" : info.sensor_mounts_json},
                  {"robot_footprint", info.robot_footprint_json.empty() ? "{}" : info.robot_footprint_json},
                  {"config", info.config_yaml}};
  if (info.camera) meta["camera_intrinsics"] = intrinsicsToJson(*info.camera);
  return meta;
}

SessionInfo sessionInfoFromMeta(const Database& db, const MetaValues& meta) {
  SessionInfo info;
  const auto get = [&](const char* key) {
    const auto it = meta.find(key);
    return it == meta.end() ? std::string() : it->second;
  };
  info.schema_version = requireIntMeta(db, meta, "schema_version");
  info.session_id = requireMeta(db, meta, "session_id");
  info.software_version = get("software_version");
  info.created_utc = get("created_utc");
  info.robot = get("robot");
  info.driver = get("driver");
  info.sensor_mounts_json = get("sensor_mounts");
  info.robot_footprint_json = get("robot_footprint");
  info.config_yaml = get("config");
  if (const auto camera = get("camera_intrinsics"); !camera.empty()) info.camera = intrinsicsFromJson(db, camera);
  return info;
}

std::string_view toString(EventLevel level) {
  switch (level) {
    case EventLevel::Info: return "info";
    case EventLevel::Warning: return "warning";
    case EventLevel::Error: return "error";
  }
  return "info";
}

EventLevel eventLevelFromString(const Database& db, std::string_view text) {
  if (text == "info") return EventLevel::Info;
  if (text == "warning") return EventLevel::Warning;
  if (text == "error") return EventLevel::Error;
  throw MapFormatError(ErrorKind::BadValue, db.path(), "events.level '" + std::string(text) + "' is not info, warning or error");
}

}  // namespace ffi::mapformat::detail
