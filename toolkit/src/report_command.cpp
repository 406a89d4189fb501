#include "report_command.hpp"

#include <fstream>
#include <iostream>

#include "command_support.hpp"
#include "ffi/mapformat/output_path.hpp"
#include "ffi/toolkit/map_review.hpp"
#include "html_report.hpp"

namespace ffi::toolkit {

void addReportCommand(CLI::App& app) {
  struct Options {
    std::string map, output = "report.html";
    ReportOptions report;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Write one self-contained HTML page about a map: summary, warnings, "
                                               "plots, keyframe thumbnails, edit history");
  cmd->add_option("map", o->map, "map (.ffimap)")->required();
  cmd->add_option("-o,--output", o->output, "HTML file to write")->capture_default_str();
  cmd->add_option("--thumbnails", o->report.max_thumbnails, "at most this many keyframe thumbnails")->capture_default_str();
  cmd->callback([o] {
    if (mapformat::sameFile(o->map, o->output)) {
      throw CommandFailure(kExitError, o->output + ": is the map itself; the report must not replace it (choose another -o, e.g. report.html)");
    }
    const auto map = mapformat::MapStore::open(o->map);
    const std::string html = renderHtmlReport(map, o->report);
    std::ofstream out(o->output, std::ios::binary);
    if (!(out << html)) throw CommandFailure(kExitError, o->output + ": cannot write the report");
    std::cout << "wrote " << o->output << " (" << html.size() / 1024 << " kB, " << reviewMap(map).size() << " warning(s))\n";
  });
}

}  // namespace ffi::toolkit
