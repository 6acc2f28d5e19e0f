#pragma once
// Where the executor and the vehicle emulator read the time (MAVSDK's Time / FakeTime are the
// model): a real flight reads the steady clock; a test or a rehearsal against the built-in
// emulator reads a ManualClock that moves only when the simulation steps it, so the result
// does not depend on how loaded the machine is.
#include <chrono>

namespace staygo {

// Seconds since the clock's origin.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
};

// Real (steady) time since construction, times `speedup` (an emulator running faster).
class SteadyClock final : public Clock {
 public:
  explicit SteadyClock(double speedup = 1.0)
      : start_(std::chrono::steady_clock::now()), speedup_(speedup) {}
  double now_s() const override {
    const std::chrono::duration<double> d = std::chrono::steady_clock::now() - start_;
    return d.count() * speedup_;
  }
  double speedup() const { return speedup_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double speedup_;
};

// The process's real clock, started at its first use (the default of every real link).
inline const Clock& steady_clock() {
  static const SteadyClock clock;
  return clock;
}

// Simulated time: moves only when told.
class ManualClock final : public Clock {
 public:
  double now_s() const override { return t_s_; }
  void advance(double dt_s) { t_s_ += dt_s; }

 private:
  double t_s_ = 0.0;
};

}  // namespace staygo
