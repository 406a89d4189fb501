#include "ffi/ros/repeat_status_topics.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>

namespace ffi::ros1 {

struct RepeatStatusTopics::Impl {
  RepeatStatusTopicNames names;
  std::string hardware_id;
  ros::Publisher status, path;
  ros::Subscriber pause;
  std::atomic<bool> paused{false};
};

RepeatStatusTopics::RepeatStatusTopics(RosNode& node, const RepeatStatusTopicNames& names, std::string hardware_id)
    : impl_(std::make_unique<Impl>()) {
  impl_->names = names;
  impl_->hardware_id = std::move(hardware_id);
  auto& h = node.handle();
  impl_->status = h.advertise<diagnostic_msgs::DiagnosticArray>(names.status_topic, 5);
  impl_->path = h.advertise<nav_msgs::Path>(names.path_topic, 2);
  auto* impl = impl_.get();
  impl_->pause = h.subscribe<std_msgs::Bool>(names.pause_topic, 5, [impl](const std_msgs::BoolConstPtr& m) { impl->paused = m->data; });
}

RepeatStatusTopics::~RepeatStatusTopics() = default;

bool RepeatStatusTopics::pauseRequested() const { return impl_->paused; }

namespace {
diagnostic_msgs::KeyValue kv(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue out;
  out.key = key;
  out.value = value;
  return out;
}
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}
}  // namespace

void RepeatStatusTopics::publish(const RepeatStatus& s, double horizon_s) {
  const ros::Time now = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus d;
  d.name = "ffi_vtr repeat";
  d.hardware_id = impl_->hardware_id;
  const bool driving = s.decision == "drive";
  const bool quiet_stop = s.stop_reason == "paused" || s.decision == "arrived";
  d.level = s.fault ? diagnostic_msgs::DiagnosticStatus::ERROR
                    : (driving || quiet_stop ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN);
  d.message = driving                 ? "driving, keyframe " + std::to_string(s.tracked) + " of " + std::to_string(s.keyframes)
              : s.decision == "arrived" ? "arrived at the last keyframe"
                                        : "stopped: " + s.stop_reason + (s.stop_detail.empty() ? "" : " (" + s.stop_detail + ")");
  d.values = {kv("route", s.route),
              kv("tracked_keyframe", std::to_string(s.tracked)),
              kv("keyframes", std::to_string(s.keyframes)),
              kv("state", s.state.empty() ? "no frame" : s.state),
              kv("decision", s.decision),
              kv("stop_reason", s.stop_reason),
              kv("v", number(s.v)),
              kv("omega", number(s.omega)),
              kv("inliers", s.inliers ? std::to_string(*s.inliers) : "none"),
              kv("p_straight", number(s.p_straight)),
              kv("detouring", s.detouring ? "true" : "false"),
              kv("paused", impl_->paused ? "true" : "false"),
              kv("frames_dropped", std::to_string(s.frames_dropped))};
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = now;
  array.status.push_back(d);
  impl_->status.publish(array);

  // The chosen candidate: the arc of the command, integrated from the robot (base frame).
  nav_msgs::Path path;
  path.header.stamp = now;
  path.header.frame_id = impl_->names.base_frame;
  const int steps = (driving && horizon_s > 0.0) ? 20 : 0;
  double x = 0, y = 0, th = 0;
  for (int i = 0; i <= steps; ++i) {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose.position.x = x;
    p.pose.position.y = y;
    p.pose.orientation.z = std::sin(th / 2);
    p.pose.orientation.w = std::cos(th / 2);
    path.poses.push_back(p);
    const double dt = steps > 0 ? horizon_s / steps : 0.0;
    x += s.v * std::cos(th) * dt;
    y += s.v * std::sin(th) * dt;
    th += s.omega * dt;
  }
  impl_->path.publish(path);
}

}  // namespace ffi::ros1
