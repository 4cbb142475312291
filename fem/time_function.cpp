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

TimeFunction TimeFunction::integrated(const TimeFunction& a, double t0) {
  TimeFunction f = a;
  f.integrated_ = true;
  f.t0_ = t0;
  f.cum_.resize(f.t_.size());
  f.cum_[0] = f.table_integral(f.t_[0]);
  for (std::size_t k = 1; k < f.t_.size(); ++k)
    f.cum_[k] = f.cum_[k - 1] + 0.5 * (f.v_[k - 1] + f.v_[k]) * (f.t_[k] - f.t_[k - 1]);
  return f;
}

double TimeFunction::value(double t) const {
  if (!integrated_) return table_value(t);
  const double s = t - t0_;
  if (s <= t_.front()) return s <= 0 ? 0.0 : table_integral(s);
  if (s >= t_.back()) return cum_.back() + v_.back() * (s - t_.back());
  const auto it = std::upper_bound(t_.begin(), t_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  return cum_[i] + 0.5 * (v_[i] + table_value(s)) * (s - t_[i]);
}

double TimeFunction::integral(double t) const {
  if (!integrated_) return table_integral(t);
  // Piecewise quadratic between the table's times (shifted by t0): Simpson is exact.
  if (t <= t0_) return 0;
  double sum = 0, a = t0_;
  auto add = [&](double b) {
    if (b <= a) return;
    sum += (b - a) / 6 * (value(a) + 4 * value(0.5 * (a + b)) + value(b));
    a = b;
  };
  for (double tk : t_) {
    if (tk + t0_ >= t) break;
    add(tk + t0_);
  }
  add(t);
  return sum;
}

double TimeFunction::table_value(double t) const {
  if (t <= t_.front()) return v_.front();
  if (t >= t_.back()) return v_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
  return v_[i] + s * (v_[i + 1] - v_[i]);
}

double TimeFunction::table_integral(double t) const {
  // Piecewise: constant v_.front() before t_.front() (from 0), trapezoids, constant after.
  if (t <= 0) return 0;
  double sum = 0, a = 0;
  auto add = [&](double b) {  // integrate from a to b (b <= t)
    if (b <= a) return;
    sum += 0.5 * (table_value(a) + table_value(b)) * (b - a);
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
