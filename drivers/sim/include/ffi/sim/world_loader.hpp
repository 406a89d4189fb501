#pragma once
// World files (YAML; docs/simulator.md describes every key). Loading validates everything a typo or a
// mistake can break, and names the field: missing keys, unknown textures, an empty plan, negative
// sizes, a teach path through a wall.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "ffi/sim/world.hpp"

namespace ffi::sim {

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `scenario`: a key of the file's `scenarios:` map, applied on top (empty: the file as written).
World loadWorld(const std::filesystem::path& file, const std::string& scenario = {});
World loadWorldFromString(const std::string& yaml, const std::string& name = "<string>", const std::string& scenario = {});

// The names of the scenarios a world file defines.
std::vector<std::string> worldScenarios(const std::filesystem::path& file);

}  // namespace ffi::sim
