#include "ffi/sim/base_simulator.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/messages/angles.hpp"

namespace ffi::sim {

BaseSimulator::BaseSimulator(const RobotSpec& robot, const BaseSpec& base, Pose start, unsigned seed)
    : robot_(robot), base_(base), rng_(seed), pose_(start), odom_{0.0, 0.0, 0.0} {}

void BaseSimulator::command(double t, double v, double omega) {
  pending_.push_back({t + base_.latency_s, std::clamp(v, -robot_.max_speed, robot_.max_speed),
                      std::clamp(omega, -robot_.max_turn_rate, robot_.max_turn_rate)});
}

void BaseSimulator::integrate(double dt, Pose& next) {
  while (!pending_.empty() && pending_.front().t <= t_) {
    target_v_ = pending_.front().v;
    target_omega_ = pending_.front().omega;
    last_command_t_ = pending_.front().t;
    pending_.pop_front();
  }
  if (t_ - last_command_t_ > base_.command_timeout_s) target_v_ = target_omega_ = 0.0;  // watchdog
  const auto approach = [dt](double current, double target, double accel) {
    const double step = accel * dt;
    return current + std::clamp(target - current, -step, step);
  };
  v_ = approach(v_, target_v_, robot_.max_accel);
  omega_ = approach(omega_, target_omega_, robot_.max_turn_accel);
  std::normal_distribution<double> slip(0.0, base_.slip_sigma);
  const double v_real = v_ * (1.0 + (base_.slip_sigma > 0 && v_ != 0.0 ? slip(rng_) : 0.0));
  const double w_real = omega_ * (1.0 + (base_.slip_sigma > 0 && omega_ != 0.0 ? slip(rng_) : 0.0));
  const double mid = next.theta + 0.5 * w_real * dt;
  next.x += v_real * dt * std::cos(mid);
  next.y += v_real * dt * std::sin(mid);
  next.theta = msg::wrapAngle(next.theta + w_real * dt);

  // Odometry integrates what the wheels report: the commanded-and-limited speeds, with its own errors.
  const double ds = std::abs(v_) * dt;
  travelled_ += ds;
  std::normal_distribution<double> walk(0.0, base_.odom_noise_sigma * std::sqrt(std::max(ds, 0.0)));
  const double odom_w = omega_ + (dt > 0 ? (base_.odom_heading_drift * ds + (ds > 0 ? walk(rng_) : 0.0)) / dt : 0.0);
  const double odom_v = v_ * (1.0 + base_.odom_scale_error);
  const double omid = odom_.theta + 0.5 * odom_w * dt;
  odom_.x += odom_v * dt * std::cos(omid);
  odom_.y += odom_v * dt * std::sin(omid);
  odom_.theta = msg::wrapAngle(odom_.theta + odom_w * dt);
}

msg::Odometry BaseSimulator::odometry() const {
  return {static_cast<msg::Nanoseconds>(std::llround(t_ * 1e9)), odom_.x, odom_.y, odom_.theta, v_, omega_};
}

}  // namespace ffi::sim
