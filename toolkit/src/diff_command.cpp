#include "diff_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "command_support.hpp"
#include "ffi/toolkit/map_diff.hpp"

namespace ffi::toolkit {

void addDiffCommand(CLI::App& app) {
  struct DiffOptions {
    std::string a, b;
    bool json = false, ignore_meta = false;
    DiffTolerance tolerance;
  };
  auto o = std::make_shared<DiffOptions>();
  CLI::App* cmd = app.add_subcommand("diff", "Compare two maps: segments, keyframes, edges and flows, routes, meta "
                                             "(exit 0 same, 1 different, 2 error)");
  cmd->add_option("a", o->a, "first map")->required();
  cmd->add_option("b", o->b, "second map")->required();
  cmd->add_flag("--json", o->json, "print the differences as JSON");
  cmd->add_option("--flow-tolerance", o->tolerance.flow_px, "edge flows closer than this (px) are the same")->capture_default_str();
  cmd->add_option("--inlier-tolerance", o->tolerance.inliers, "edge inlier counts closer than this are the same")->capture_default_str();
  cmd->add_flag("--ignore-meta", o->ignore_meta, "do not compare the feature backend, build parameters and sources");
  cmd->callback([o] {
    o->tolerance.compare_meta = !o->ignore_meta;
    const auto a = mapformat::MapStore::open(o->a);
    const auto b = mapformat::MapStore::open(o->b);
    const MapDiff diff = diffMaps(a, b, o->tolerance);
    if (o->json) {
      nlohmann::json j = {{"a", o->a}, {"b", o->b}, {"same", diff.same()}, {"differences", nlohmann::json::array()}};
      for (const auto& d : diff.differences) {
        j["differences"].push_back({{"what", d.what}, {"change", d.change}, {"key", d.key}, {"detail", d.detail}});
      }
      std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else if (diff.same()) {
      std::cout << "same\n";
    } else {
      for (const auto& d : diff.differences) {
        std::cout << (d.change == "added" ? "+ " : d.change == "removed" ? "- " : "~ ") << d.what << " " << d.key
                  << (d.detail.empty() ? "" : ": " + d.detail) << "\n";
      }
      std::cout << diff.differences.size() << " difference(s)\n";
    }
    if (!diff.same()) throw CommandFailure(kExitVerdict, "");
  });
}

}  // namespace ffi::toolkit
