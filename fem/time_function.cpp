#include "fem/time_function.hpp"

#include <algorithm>

namespace fdem::fem {

TimeFunction TimeFunction::constant(double value) {
  TimeFunction f;
  f.t_ = {0.0};
  f.v_ = {value};
  return f;
}

TimeFunction TimeFunction::ramp(double value, double t_ramp) {
  TimeFunction f;
  f.t_ = {0.0, t_ramp};
  f.v_ = {0.0, value};
  return f;
}

TimeFunction TimeFunction::table(std::vector<double> t, std::vector<double> v) {
  TimeFunction f;
  f.t_ = std::move(t);
  f.v_ = std::move(v);
  return f;
}

double TimeFunction::value(double t) const {
  if (t <= t_.front()) return v_.front();
  if (t >= t_.back()) return v_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
  return v_[i] + s * (v_[i + 1] - v_[i]);
}

double TimeFunction::integral(double t) const {
  // Piecewise: constant v_.front() before t_.front() (from 0), trapezoids, constant after.
  if (t <= 0) return 0;
  double sum = 0, a = 0;
  auto add = [&](double b) {  // integrate from a to b (b <= t)
    if (b <= a) return;
    sum += 0.5 * (value(a) + value(b)) * (b - a);
    a = b;
  };
  for (double tk : t_) {
    if (tk >= t) break;
    add(tk);
  }
  add(t);
  return sum;
}

}  // namespace fdem::fem
