// ffi-map: the offline map toolkit.
#include <CLI/CLI.hpp>

#include <iostream>

#include "command_support.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/version.hpp"
#include "build_command.hpp"
#include "check_command.hpp"
#include "inspect_command.hpp"
#include "match_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ffi-map: build, inspect and compare ffi-vtr keyframe-graph maps (.ffimap)"};
  app.set_version_flag("--version", std::string(ffi::kSoftwareName) + " " + ffi::kSoftwareVersion);
  app.require_subcommand(1);
  ffi::toolkit::addBuildCommand(app);
  ffi::toolkit::addInspectCommand(app);
  ffi::toolkit::addCheckCommand(app);
  ffi::toolkit::addMatchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : ffi::toolkit::kExitError;
  } catch (const ffi::toolkit::CommandFailure& e) {
    if (*e.what()) std::cerr << "ffi-map: " << e.what() << "\n";
    return e.code();
  } catch (const ffi::mapformat::MapFormatError& e) {
    std::cerr << "ffi-map: " << e.what() << "\n";
    return ffi::toolkit::kExitError;
  } catch (const std::exception& e) {
    std::cerr << "ffi-map: " << e.what() << "\n";
    return ffi::toolkit::kExitError;
  }
  return ffi::toolkit::kExitOk;
}
