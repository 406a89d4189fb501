#include "ffi/repeat/repeat_config.hpp"

#include "ffi/config/yaml_section.hpp"

namespace ffi::repeat {

RepeatConfig repeatConfigFromYaml(const YAML::Node& root, const std::string& source) {
  RepeatConfig c;
  config::YamlSection r(root["repeat"], source + ": repeat");
  r.read("max_duration_s", c.max_duration_s);
  auto t = r.child("tracking");
  t.read("min_inliers", c.tracking.min_inliers).read("search_window", c.tracking.search_window);
  t.read("lost_after_frames", c.tracking.lost_after_frames).read("process_noise", c.tracking.process_noise);
  t.read("measurement_noise", c.tracking.measurement_noise);
  t.finish();
  auto p = r.child("probability");
  p.read("sigma_px", c.probability.sigma_px).read("reference_width_px", c.probability.reference_width_px);
  p.read("sigma_w", c.probability.sigma_w).read("expected_direction", c.probability.expected_direction);
  p.finish();
  auto g = r.child("grid");
  g.read("size_m", c.grid.size_m).read("cell_m", c.grid.cell_m).read("max_range_m", c.grid.max_range_m);
  g.read("self_radius_m", c.grid.self_radius_m).read("voxel_m", c.grid.voxel_m);
  g.read("outlier_neighbours", c.grid.outlier_neighbours).read("outlier_stddev", c.grid.outlier_stddev);
  g.read("robot_radius_m", c.grid.robot_radius_m).read("safety_margin_m", c.grid.safety_margin_m);
  g.read("lidar_x_m", c.grid.lidar_x_m).read("lidar_y_m", c.grid.lidar_y_m);
  g.finish();
  auto k = r.child("candidates");
  k.read("speed", c.candidates.speed).read("slow_speed", c.candidates.slow_speed).read("speed_levels", c.candidates.speed_levels);
  k.read("max_turn_rate", c.candidates.max_turn_rate).read("turn_samples", c.candidates.turn_samples);
  k.read("horizon_s", c.candidates.horizon_s).read("step_s", c.candidates.step_s);
  k.read("min_turn_radius_m", c.candidates.min_turn_radius_m).read("corner_lookahead_m", c.candidates.corner_lookahead_m);
  k.read("corner_turn_deg", c.candidates.corner_turn_deg).read("max_goal_deviation_deg", c.candidates.max_goal_deviation_deg);
  k.finish();
  auto s = r.child("safety");
  s.read("camera_timeout_s", c.safety.camera_timeout_s).read("lidar_timeout_s", c.safety.lidar_timeout_s);
  s.read("command_timeout_s", c.safety.command_timeout_s);
  s.finish();
  auto e = r.child("end");
  e.read("scale_ratio_reached", c.end.scale_ratio_reached).read("confirm_frames", c.end.confirm_frames);
  e.finish();
  r.finish();
  c.vision = vision::visionConfigFromYaml(config::YamlSection(root["vision"], source + ": vision"));
  return c;
}

YAML::Node toYaml(const RepeatConfig& c) {
  YAML::Node n;
  auto r = n["repeat"];
  r["max_duration_s"] = c.max_duration_s;
  r["tracking"]["min_inliers"] = c.tracking.min_inliers;
  r["tracking"]["search_window"] = c.tracking.search_window;
  r["tracking"]["lost_after_frames"] = c.tracking.lost_after_frames;
  r["tracking"]["process_noise"] = c.tracking.process_noise;
  r["tracking"]["measurement_noise"] = c.tracking.measurement_noise;
  r["probability"]["sigma_px"] = c.probability.sigma_px;
  r["probability"]["reference_width_px"] = c.probability.reference_width_px;
  r["probability"]["sigma_w"] = c.probability.sigma_w;
  r["probability"]["expected_direction"] = c.probability.expected_direction;
  r["grid"]["size_m"] = c.grid.size_m;
  r["grid"]["cell_m"] = c.grid.cell_m;
  r["grid"]["max_range_m"] = c.grid.max_range_m;
  r["grid"]["self_radius_m"] = c.grid.self_radius_m;
  r["grid"]["voxel_m"] = c.grid.voxel_m;
  r["grid"]["outlier_neighbours"] = c.grid.outlier_neighbours;
  r["grid"]["outlier_stddev"] = c.grid.outlier_stddev;
  r["grid"]["robot_radius_m"] = c.grid.robot_radius_m;
  r["grid"]["safety_margin_m"] = c.grid.safety_margin_m;
  r["grid"]["lidar_x_m"] = c.grid.lidar_x_m;
  r["grid"]["lidar_y_m"] = c.grid.lidar_y_m;
  r["candidates"]["speed"] = c.candidates.speed;
  r["candidates"]["slow_speed"] = c.candidates.slow_speed;
  r["candidates"]["speed_levels"] = c.candidates.speed_levels;
  r["candidates"]["max_turn_rate"] = c.candidates.max_turn_rate;
  r["candidates"]["turn_samples"] = c.candidates.turn_samples;
  r["candidates"]["horizon_s"] = c.candidates.horizon_s;
  r["candidates"]["step_s"] = c.candidates.step_s;
  r["candidates"]["min_turn_radius_m"] = c.candidates.min_turn_radius_m;
  r["candidates"]["corner_lookahead_m"] = c.candidates.corner_lookahead_m;
  r["candidates"]["corner_turn_deg"] = c.candidates.corner_turn_deg;
  r["candidates"]["max_goal_deviation_deg"] = c.candidates.max_goal_deviation_deg;
  r["safety"]["camera_timeout_s"] = c.safety.camera_timeout_s;
  r["safety"]["lidar_timeout_s"] = c.safety.lidar_timeout_s;
  r["safety"]["command_timeout_s"] = c.safety.command_timeout_s;
  r["end"]["scale_ratio_reached"] = c.end.scale_ratio_reached;
  r["end"]["confirm_frames"] = c.end.confirm_frames;
  n["vision"] = vision::toYaml(c.vision);
  return n;
}

}  // namespace ffi::repeat
