#pragma once
// Progress line for long runs: step, simulated time, steps/s and ETA, at most once a second.
#include <chrono>
#include <cstdint>
#include <string>

namespace fdem::core {

class Progress {
 public:
  Progress(std::string label, std::int64_t total_steps, bool enabled = true);
  void update(std::int64_t step, double time);  // prints if a second has passed
  void finish(std::int64_t step, double time);

 private:
  using Clock = std::chrono::steady_clock;
  void print(std::int64_t step, double time, bool final);
  std::string label_;
  std::int64_t total_;
  bool enabled_;
  Clock::time_point start_, last_;
};

}  // namespace fdem::core
