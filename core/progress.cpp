#include "core/progress.hpp"

#include <cstdio>

namespace fdem::core {

Progress::Progress(std::string label, std::int64_t total_steps, bool enabled)
    : label_(std::move(label)), total_(total_steps), enabled_(enabled) {
  start_ = last_ = Clock::now();
}

void Progress::update(std::int64_t step, double time) {
  if (!enabled_) return;
  // steady_clock::now() costs some 20 ns: cheap next to a time step or a chunk of them.
  const auto now = Clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  print(step, time, false);
}

void Progress::finish(std::int64_t step, double time) {
  if (enabled_) print(step, time, true);
}

void Progress::print(std::int64_t step, double time, bool final) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? step / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - step) / rate : 0.0;
  std::fprintf(stderr, "[%s] step %lld/%lld  t=%.6g s  %.3g steps/s  %s %.0f s\n", label_.c_str(),
               static_cast<long long>(step), static_cast<long long>(total_), time, rate,
               final ? "elapsed" : "ETA", final ? elapsed : eta);
}

}  // namespace fdem::core
