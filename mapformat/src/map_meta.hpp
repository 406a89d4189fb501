#pragma once
// MapInfo <-> meta rows of a map file (keys listed in docs/map-format.md).

#include "ffi/mapformat/map_records.hpp"
#include "value_codec.hpp"

namespace ffi::mapformat::detail {

MetaValues mapInfoToMeta(const MapInfo& info);
MapInfo mapInfoFromMeta(const Database& db, const MetaValues& meta);

}  // namespace ffi::mapformat::detail
