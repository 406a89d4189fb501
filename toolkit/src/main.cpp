// ffi-map: the offline map toolkit.
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <iostream>

#include "command_support.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/version.hpp"
#include "build_command.hpp"
#include "check_command.hpp"
#include "config_command.hpp"
#include "diff_command.hpp"
#include "edit_command.hpp"
#include "import_bag_command.hpp"
#include "inspect_command.hpp"
#include "match_command.hpp"
#include "report_command.hpp"
#include "telemetry_command.hpp"
#include "upgrade_command.hpp"

int main(int argc, char** argv) {
  // Our own messages say what went wrong; OpenCV's warnings on stderr would only repeat it.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"ffi-map: build, inspect and compare ffi-vtr keyframe-graph maps (.ffimap)"};
  app.set_version_flag("--version", std::string(ffi::kSoftwareName) + " " + ffi::kSoftwareVersion);
  app.require_subcommand(1);
  ffi::toolkit::addBuildCommand(app);
  ffi::toolkit::addInspectCommand(app);
  ffi::toolkit::addReportCommand(app);
  ffi::toolkit::addCheckCommand(app);
  ffi::toolkit::addEditCommand(app);
  ffi::toolkit::addStitchCommand(app);
  ffi::toolkit::addDiffCommand(app);
  ffi::toolkit::addMatchCommand(app);
  ffi::toolkit::addConfigCommand(app);
  ffi::toolkit::addTelemetryCommand(app);
  ffi::toolkit::addImportBagCommand(app);
  ffi::toolkit::addUpgradeCommand(app);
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
