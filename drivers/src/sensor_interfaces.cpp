#include "ffi/drivers/sensor_interfaces.hpp"

#include <thread>

namespace ffi::drivers {

const char* toString(ReadStatus status) {
  switch (status) {
    case ReadStatus::Ok: return "ok";
    case ReadStatus::Timeout: return "timeout";
    case ReadStatus::EndOfStream: return "end of stream";
    case ReadStatus::Error: return "error";
  }
  return "?";
}

Nanoseconds WallClock::now() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void WallClock::sleepUntil(Nanoseconds t) {
  const Nanoseconds wait = t - now();
  if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
}

void SimulatedClock::sleepUntil(Nanoseconds t) {
  Nanoseconds current = now_.load();
  while (t > current && !now_.compare_exchange_weak(current, t)) {
  }
}

}  // namespace ffi::drivers
