#pragma once
// A stored JSON value read as a C++ type without undefined behaviour. nlohmann's get<int>() converts a
// JSON number to an integer with a plain cast: 1e55 (or 2.5, or -1 into a size_t) becomes whatever the
// cast gives, and an out-of-range float-to-integer cast is undefined behaviour (found by fuzzing the
// telemetry reader). Every reader of a file someone may have edited (telemetry, map meta, benchmark
// results) goes through jsonValueAs instead: an integer must be a whole JSON integer within the type's
// range, and anything else that does not convert is "no value", for the caller to name in its error.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <type_traits>

namespace ffi::mapformat {

template <class T>
std::optional<T> jsonValueAs(const nlohmann::json& v) {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
      return static_cast<T>(u);
    }
    if (v.is_number_integer()) {
      const auto i = v.get<std::int64_t>();
      if constexpr (std::is_unsigned_v<T>) {
        if (i < 0 || static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
      } else {
        if (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) || i > static_cast<std::int64_t>(std::numeric_limits<T>::max())) return std::nullopt;
      }
      return static_cast<T>(i);
    }
    return std::nullopt;  // a float (2.5, 1e55), text, null, ...
  } else {
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      return std::nullopt;
    }
  }
}

// A JSON object of integers (e.g. counts by name); nullopt when it is not one.
template <class T>
std::optional<std::map<std::string, T>> jsonIntegerMap(const nlohmann::json& v) {
  if (!v.is_object()) return std::nullopt;
  std::map<std::string, T> out;
  for (const auto& [key, value] : v.items()) {
    const auto n = jsonValueAs<T>(value);
    if (!n) return std::nullopt;
    out[key] = *n;
  }
  return out;
}

}  // namespace ffi::mapformat
