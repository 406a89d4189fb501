#include "upgrade_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "command_support.hpp"
#include "ffi/mapformat/file_kind.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/mapformat/session_store.hpp"

namespace ffi::toolkit {

namespace {

struct UpgradeOptions {
  std::string file;
  bool json = false;
};

int runUpgrade(const UpgradeOptions& o) {
  const auto probe = mapformat::probeFile(o.file);  // refuses foreign, damaged and newer files
  const int current = probe.kind == mapformat::FileKind::Map ? mapformat::kMapSchemaVersion : mapformat::kSessionSchemaVersion;
  const int from = probe.schema_version;
  if (from < current) {
    // Opening for writing runs the migrations in one transaction: a failure leaves the file as it was.
    if (probe.kind == mapformat::FileKind::Map) {
      auto map = mapformat::MapStore::open(o.file, mapformat::MapAccess::ReadWrite);
      const nlohmann::json parameters = {{"from_schema", from}, {"to_schema", current}};
      map.appendHistory({0, "", "upgrade", parameters.dump(), ""});
    } else {
      throw CommandFailure(kExitError, o.file + ": session schema " + std::to_string(from) + " has no migration in this build");
    }
  }
  if (o.json) {
    const nlohmann::json j = {{"file", o.file}, {"kind", mapformat::toString(probe.kind)}, {"from_schema", from}, {"schema", current},
                              {"migrated", from < current}};
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (from < current) {
    std::cout << o.file << ": " << mapformat::toString(probe.kind) << " schema " << from << " -> " << current << "\n";
  } else {
    std::cout << o.file << ": already " << mapformat::toString(probe.kind) << " schema " << current << ", nothing to do\n";
  }
  return kExitOk;
}

}  // namespace

void addUpgradeCommand(CLI::App& app) {
  auto o = std::make_shared<UpgradeOptions>();
  CLI::App* cmd = app.add_subcommand("upgrade",
                                     "Migrate a map written by an older ffi-vtr to this build's schema, in place (one transaction; "
                                     "older ffi-vtr builds then refuse it as newer: keep a copy if they must still read it)");
  cmd->add_option("file", o->file, "map (.ffimap) or session (.ffisession)")->required();
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback([o] { runUpgrade(*o); });
}

}  // namespace ffi::toolkit
