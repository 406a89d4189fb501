#include "bench_table.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "ffi/toolkit/line_chart.hpp"

namespace ffi::toolkit::bench {

namespace {

std::pair<double, double> meanStd(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double sum = 0.0;
  for (const double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return {mean, 0.0};
  double sq = 0.0;
  for (const double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / static_cast<double>(v.size() - 1))};
}

std::vector<const RunResult*> select(const std::vector<RunResult>& runs, const std::string& cell, const std::string& method) {
  std::vector<const RunResult*> out;
  for (const auto& r : runs) {
    if (r.cell == cell && r.method == method) out.push_back(&r);
  }
  std::sort(out.begin(), out.end(), [](const RunResult* a, const RunResult* b) { return a->seed < b->seed; });
  return out;
}

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

const cv::Scalar kColours[] = {{200, 80, 0}, {0, 120, 230}, {40, 160, 40}, {160, 40, 160}, {0, 60, 200}, {120, 120, 0}, {90, 90, 90}};

}  // namespace

CellStats cellStats(const std::vector<const RunResult*>& runs) {
  CellStats s;
  std::vector<double> end, lateral, ratio, dps;
  for (const auto* r : runs) {
    s.min_clearance_m = s.runs == 0 ? r->min_clearance_m : std::min(s.min_clearance_m, r->min_clearance_m);
    for (const auto& [reason, count] : r->safety_stops_by_reason) s.safety_stops[reason] += count;
    ++s.runs;
    if (r->arrived) ++s.arrived;
    if (r->arrived && r->end_point_distance_m <= kReachedEndM) ++s.reached;
    s.collisions += r->collisions;
    s.wall_s += r->wall_s;
    end.push_back(r->end_point_distance_m);
    lateral.push_back(r->lateral_rmse_m);
    ratio.push_back(r->duration_ratio);
    dps.push_back(r->decisions_per_s);
  }
  std::tie(s.end_mean, s.end_std) = meanStd(end);
  std::tie(s.lateral_mean, s.lateral_std) = meanStd(lateral);
  s.duration_ratio_mean = meanStd(ratio).first;
  s.decisions_per_s_mean = meanStd(dps).first;
  return s;
}

TableLayout layoutOf(const std::vector<RunResult>& runs, const TableLayout& preferred) {
  TableLayout out;
  const auto add = [](std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  const auto present = [&](const std::string& name, bool cell) {
    return std::any_of(runs.begin(), runs.end(), [&](const RunResult& r) { return (cell ? r.cell : r.method) == name; });
  };
  for (const auto& c : preferred.cells) {
    if (present(c, true)) add(out.cells, c);
  }
  for (const auto& m : preferred.methods) {
    if (present(m, false)) add(out.methods, m);
  }
  for (const auto& r : runs) {
    add(out.cells, r.cell);
    add(out.methods, r.method);
  }
  return out;
}

std::string markdownTables(const std::vector<RunResult>& runs, const TableLayout& layout) {
  std::ostringstream md;
  const auto table = [&](const std::string& title, const std::function<std::string(const CellStats&)>& value) {
    md << "**" << title << "**\n\n| method |";
    for (const auto& c : layout.cells) md << " " << c << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < layout.cells.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& m : layout.methods) {
      md << "| " << m << " |";
      for (const auto& c : layout.cells) {
        const auto selected = select(runs, c, m);
        md << " " << (selected.empty() ? std::string("-") : value(cellStats(selected))) << " |";
      }
      md << "\n";
    }
    md << "\n";
  };
  const auto arrivedNote = [](const CellStats& s) { return s.arrived < s.runs ? " (" + std::to_string(s.arrived) + "/" + std::to_string(s.runs) + " arrived)" : ""; };
  table("End-point distance, m (mean +- standard deviation over seeds; every run, arrived or not)",
        [&](const CellStats& s) { return fixed(s.end_mean, 2) + " +- " + fixed(s.end_std, 2) + arrivedNote(s); });
  table("Lateral deviation from the taught path, RMSE, m", [](const CellStats& s) { return fixed(s.lateral_mean, 3) + " +- " + fixed(s.lateral_std, 3); });
  table("Arrived (declared arrival / runs; in brackets: of them within 1 m of the taught end)", [](const CellStats& s) {
    return std::to_string(s.arrived) + "/" + std::to_string(s.runs) + " (" + std::to_string(s.reached) + ")";
  });
  table("Collisions (sum over runs)", [](const CellStats& s) { return std::to_string(s.collisions); });
  table("Minimum clearance to any obstacle over the runs, m", [](const CellStats& s) { return fixed(s.min_clearance_m, 2); });
  table("Duration / taught duration (mean)", [](const CellStats& s) { return fixed(s.duration_ratio_mean, 2); });
  table("Safety stops by reason (stop episodes, summed over runs)", [](const CellStats& s) {
    if (s.safety_stops.empty()) return std::string("0");
    std::string text;
    for (const auto& [reason, count] : s.safety_stops) text += (text.empty() ? "" : ", ") + reason + " " + std::to_string(count);
    return text;
  });
  // What the runs cost: minutes of wall time (the teaches and maps not included), per method and in all.
  table("Run time on the machine that ran them, minutes (sum over seeds; teach and map not included)",
        [](const CellStats& s) { return fixed(s.wall_s / 60.0, 1); });
  std::vector<const RunResult*> all;
  md << "Run time per method (all cells):";
  for (const auto& m : layout.methods) {
    std::vector<const RunResult*> of_method;
    for (const auto& c : layout.cells) {
      for (const auto* r : select(runs, c, m)) of_method.push_back(r);
    }
    all.insert(all.end(), of_method.begin(), of_method.end());
    md << (m == layout.methods.front() ? " " : ", ") << m << " " << fixed(cellStats(of_method).wall_s / 60.0, 1) << " min";
  }
  const CellStats total = cellStats(all);
  md << "; all " << total.runs << " runs: " << fixed(total.wall_s / 60.0, 1) << " min (" << fixed(total.wall_s / 3600.0, 2) << " h).\n\n";
  std::vector<const RunResult*> failed;
  for (const auto& m : layout.methods) {
    for (const auto& c : layout.cells) {
      for (const auto* r : select(runs, c, m)) {
        if (!r->arrived) failed.push_back(r);
      }
    }
  }
  md << "**Runs that did not arrive** (" << failed.size() << " of " << runs.size() << ")\n\n";
  for (const auto* r : failed) {
    md << "- " << r->cell << " / " << r->method << " / seed " << r->seed << ": " << r->why_not << "; stopped " << fixed(r->end_point_distance_m, 2)
       << " m from the end, " << r->collisions << " collisions\n";
  }
  if (!failed.empty()) md << "\n";
  return md.str();
}

std::vector<std::filesystem::path> drawFigures(const std::vector<RunResult>& runs, const TableLayout& layout, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  // End-point distance: x = cell (methods side by side within it), every run a point.
  {
    ChartSpec spec;
    spec.title = "End-point distance per run (x: cell " + std::to_string(1) + ".." + std::to_string(layout.cells.size()) + ", methods side by side)";
    spec.x_label = "cell: ";
    for (std::size_t c = 0; c < layout.cells.size(); ++c) {
      spec.x_label += (c ? ", " : "") + std::to_string(c + 1) + " " + layout.cells[c];
      spec.x_ticks.emplace_back(static_cast<double>(c + 1), std::to_string(c + 1));
    }
    spec.y_label = "end-point distance (m)";
    const double width = 0.6 / std::max<std::size_t>(1, layout.methods.size());
    for (std::size_t m = 0; m < layout.methods.size(); ++m) {
      ChartSeries s;
      s.label = layout.methods[m];
      s.colour = kColours[m % std::size(kColours)];
      s.points = true;
      for (std::size_t c = 0; c < layout.cells.size(); ++c) {
        for (const auto* r : select(runs, layout.cells[c], layout.methods[m])) {
          s.x.push_back(static_cast<double>(c + 1) - 0.3 + width * (static_cast<double>(m) + 0.5));
          s.y.push_back(r->end_point_distance_m);
        }
      }
      spec.series.push_back(s);
    }
    spec.horizontal_lines = {0.0};
    const auto file = dir / "end_point_distance.png";
    cv::imwrite(file.string(), drawLineChart(spec, {1200, 480}));
    written.push_back(file);
  }
  // Trajectories per cell: the taught path and the lowest seed of each method.
  for (const auto& cell : layout.cells) {
    ChartSpec spec;
    spec.title = "Cell " + cell + ": taught path (black) and the repeats (true positions, lowest seed)";
    spec.x_label = "x (m)";
    spec.y_label = "y (m)";
    spec.equal_aspect = true;
    bool have_taught = false;
    for (std::size_t m = 0; m < layout.methods.size(); ++m) {
      const auto selected = select(runs, cell, layout.methods[m]);
      if (selected.empty()) continue;
      const RunResult& r = *selected.front();
      if (!have_taught && !r.taught_path.empty()) {
        ChartSeries t;
        t.label = "taught";
        t.colour = {0, 0, 0};
        for (const auto& p : r.taught_path) {
          t.x.push_back(p[0]);
          t.y.push_back(p[1]);
        }
        spec.series.push_back(t);
        have_taught = true;
      }
      ChartSeries s;
      s.label = layout.methods[m] + (r.arrived ? "" : " (not arrived)");
      s.colour = kColours[m % std::size(kColours)];
      for (const auto& p : r.trajectory) {
        s.x.push_back(p[0]);
        s.y.push_back(p[1]);
      }
      spec.series.push_back(s);
    }
    const auto file = dir / ("trajectories_" + cell + ".png");
    cv::imwrite(file.string(), drawLineChart(spec, {1000, 800}));
    written.push_back(file);
  }
  return written;
}

}  // namespace ffi::toolkit::bench
