#include "edit_command.hpp"

#include <iostream>
#include <set>
#include <sstream>

#include "command_support.hpp"
#include "ffi/cli/command_line.hpp"
#include "ffi/config/yaml_section.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/toolkit/map_build_config.hpp"
#include "ffi/toolkit/map_editor.hpp"
#include "ffi/vision/vision_error.hpp"

namespace ffi::toolkit {

namespace {

// "3,5,10-12" -> {3, 5, 10, 11, 12}; empty and overlapping ranges are errors.
std::vector<std::int64_t> parseIdList(const std::string& text) {
  std::vector<std::int64_t> ids;
  std::set<std::int64_t> seen;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    std::int64_t first = 0, last = 0;
    try {
      const auto dash = item.find('-', 1);
      first = std::stoll(item.substr(0, dash));
      last = dash == std::string::npos ? first : std::stoll(item.substr(dash + 1));
    } catch (const std::exception&) {
      throw CommandFailure(kExitError, "--keyframes: '" + item + "' is not an id or a range like 10-12");
    }
    if (last < first) throw CommandFailure(kExitError, "--keyframes: the range " + item + " is empty");
    for (std::int64_t id = first; id <= last; ++id) {
      if (!seen.insert(id).second) throw CommandFailure(kExitError, "--keyframes: keyframe " + std::to_string(id) + " is given twice (overlapping ranges)");
      ids.push_back(id);
    }
  }
  if (ids.empty()) throw CommandFailure(kExitError, "--keyframes: no keyframe ids given");
  return ids;
}

// Edge flows are recomputed with the settings the map was built with.
EditConfig editConfigFor(const mapformat::MapStore& map) {
  EditConfig config;
  try {
    if (!map.info().build_parameters_yaml.empty()) {
      config.estimator = mapBuildConfigFromYaml(YAML::Load(map.info().build_parameters_yaml), map.path().string() + " (build_parameters)").vision.estimator;
    }
  } catch (const std::exception&) {
    // A map from another version: the defaults are the best guess.
  }
  return config;
}

template <class Edit>
int runEdit(const std::string& file, int min_junction_inliers, Edit&& edit) {
  try {
    auto map = mapformat::MapStore::open(file, mapformat::MapAccess::ReadWrite);
    EditConfig config = editConfigFor(map);
    if (min_junction_inliers > 0) config.min_junction_inliers = min_junction_inliers;
    MapEditor editor(map, config);
    const EditSummary summary = edit(editor);
    std::cout << file << ": " << summary.description << "\n";
  } catch (const EditError& e) {
    throw CommandFailure(kExitError, e.what());
  } catch (const mapformat::MapFormatError& e) {
    throw CommandFailure(kExitError, e.what());
  } catch (const vision::VisionError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  return kExitOk;
}

struct EditOptions {
  std::string map, keyframes, segment, new_name, first, second;
  bool redundant = false;
  int at = -1, head = 0, tail = 0, min_junction_inliers = 0;
};

}  // namespace

void addEditCommand(CLI::App& app) {
  auto o = std::make_shared<EditOptions>();
  CLI::App* edit = app.add_subcommand("edit", "Change a map: prune, split, merge, trim, rename (each edit is one transaction, "
                                              "recorded in the edit history)");
  edit->add_option("map", o->map, "map to edit (.ffimap)")->required();
  edit->require_subcommand(1);

  CLI::App* prune = edit->add_subcommand("prune", "Remove keyframes by id (see ffi-map inspect --keyframes), or the redundant ones");
  prune->add_option("--keyframes", o->keyframes, "ids and ranges, e.g. 4,9-12");
  prune->add_flag("--redundant", o->redundant, "remove keyframes whose neighbours match each other well enough");
  prune->add_option("--segment", o->segment, "segment for --redundant");
  prune->callback([o] {
    if (o->redundant == !o->keyframes.empty()) throw CommandFailure(kExitError, "prune: give either --keyframes or --redundant --segment NAME");
    if (o->redundant && o->segment.empty()) throw CommandFailure(kExitError, "prune --redundant needs --segment NAME");
    runEdit(o->map, 0, [&](MapEditor& e) { return o->redundant ? e.pruneRedundant(o->segment) : e.prune(parseIdList(o->keyframes)); });
  });

  CLI::App* split = edit->add_subcommand("split", "Split a segment: keyframes from --at SEQ on become a new segment");
  split->add_option("--segment", o->segment, "segment to split")->required();
  split->add_option("--at", o->at, "seq of the first keyframe of the new segment")->required();
  split->add_option("--name", o->new_name, "name of the new segment")->required();
  split->callback([o] { runEdit(o->map, 0, [&](MapEditor& e) { return e.split(o->segment, o->at, o->new_name); }); });

  CLI::App* merge = edit->add_subcommand("merge", "Append segment SECOND to FIRST (the junction is verified by matching)");
  merge->add_option("first", o->first, "segment that continues")->required();
  merge->add_option("second", o->second, "segment appended to it (and removed)")->required();
  merge->add_option("--min-inliers", o->min_junction_inliers, "verified matches the junction needs (default 40)")->check(ffi::cli::finiteIn(8, 100000));
  merge->callback([o] { runEdit(o->map, o->min_junction_inliers, [&](MapEditor& e) { return e.merge(o->first, o->second); }); });

  CLI::App* trim = edit->add_subcommand("trim", "Remove keyframes from a segment's start (--head) and end (--tail)");
  trim->add_option("--segment", o->segment, "segment to trim")->required();
  trim->add_option("--head", o->head, "keyframes to remove from the start");
  trim->add_option("--tail", o->tail, "keyframes to remove from the end");
  trim->callback([o] { runEdit(o->map, 0, [&](MapEditor& e) { return e.trim(o->segment, o->head, o->tail); }); });

  CLI::App* rename = edit->add_subcommand("rename", "Rename a segment");
  rename->add_option("segment", o->segment, "current name")->required();
  rename->add_option("new_name", o->new_name, "new name")->required();
  rename->callback([o] { runEdit(o->map, 0, [&](MapEditor& e) { return e.rename(o->segment, o->new_name); }); });
}

void addStitchCommand(CLI::App& app) {
  struct StitchOptions {
    std::string map, route;
    std::vector<std::string> segments;
    int min_inliers = 0;
  };
  auto o = std::make_shared<StitchOptions>();
  CLI::App* cmd = app.add_subcommand("stitch", "Make a multi-segment route; each junction is found and verified by matching");
  cmd->add_option("map", o->map, "map (.ffimap)")->required();
  cmd->add_option("--route", o->route, "name of the new route")->required();
  cmd->add_option("segments", o->segments, "segments in driving order")->required();
  cmd->add_option("--min-inliers", o->min_inliers, "verified matches a junction needs (default 40)")->check(ffi::cli::finiteIn(8, 100000));
  cmd->callback([o] { runEdit(o->map, o->min_inliers, [&](MapEditor& e) { return e.stitch(o->route, o->segments); }); });
}

}  // namespace ffi::toolkit
