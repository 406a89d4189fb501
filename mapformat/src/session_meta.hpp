#pragma once
// SessionInfo <-> meta rows of a session file (keys listed in docs/map-format.md).

#include <string_view>

#include "ffi/mapformat/session_records.hpp"
#include "value_codec.hpp"

namespace ffi::mapformat::detail {

MetaValues sessionInfoToMeta(const SessionInfo& info);
SessionInfo sessionInfoFromMeta(const Database& db, const MetaValues& meta);

std::string_view toString(EventLevel level);
EventLevel eventLevelFromString(const Database& db, std::string_view text);

}  // namespace ffi::mapformat::detail
