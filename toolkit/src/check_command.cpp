#include "check_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "command_support.hpp"
#include "ffi/mapformat/integrity.hpp"

namespace ffi::toolkit {

namespace {

struct CheckOptions {
  std::string file;
  bool json = false;
};

int runCheck(const CheckOptions& o) {
  std::error_code ec;
  if (!std::filesystem::exists(o.file, ec)) throw CommandFailure(kExitError, o.file + ": no such file");
  const auto report = mapformat::checkIntegrity(o.file);
  if (o.json) {
    nlohmann::json j = {{"file", o.file}, {"ok", report.ok()}, {"schema_version", report.schema_version}};
    j["kind"] = report.kind ? nlohmann::json(mapformat::toString(*report.kind)) : nlohmann::json(nullptr);
    j["problems"] = nlohmann::json::array();
    for (const auto& p : report.problems) j["problems"].push_back({{"check", p.check}, {"message", p.message}});
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    if (report.ok()) {
      std::cout << o.file << ": ok (" << mapformat::toString(*report.kind) << ", schema version " << report.schema_version
                << ")\n";
    } else {
      std::cout << o.file << ": " << report.problems.size() << " problem(s)\n";
      for (const auto& p : report.problems) std::cout << "  [" << p.check << "] " << p.message << "\n";
    }
  }
  return report.ok() ? kExitOk : kExitVerdict;
}

}  // namespace

void addCheckCommand(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Check a map or session file: SQLite integrity, schema, references, blob sizes, NaN (exit 0 ok, 1 problems, 2 error)");
  cmd->add_option("file", o->file, "map (.ffimap) or session (.ffisession)")->required();
  cmd->add_flag("--json", o->json, "print the report as JSON");
  cmd->callback([o] {
    const int code = runCheck(*o);
    if (code != kExitOk) throw CommandFailure(code, "");
  });
}

}  // namespace ffi::toolkit
