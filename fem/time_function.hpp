#pragma once
// Amplitude of a boundary condition as a function of time (explicit) or of the load
// factor (quasi-static): constant, ramp (0 at t = 0 to value at t_ramp, then constant) or
// piecewise-linear table, constant beyond its ends. All are stored as a table.
#include <vector>

namespace fdem::fem {

class TimeFunction {
 public:
  TimeFunction() : t_{0.0}, v_{0.0} {}
  static TimeFunction constant(double value);
  static TimeFunction ramp(double value, double t_ramp);
  // Strictly increasing times, same number of values (checked by the caller/case reader).
  static TimeFunction table(std::vector<double> t, std::vector<double> v);
  // The running integral of a table from t0: value(t) = int_t0^t a(s) ds (0 before t0),
  // e.g. a ground velocity from an acceleration record that starts at t0 (docs/theory.md
  // eq. 3.35). Its integral() is exact too (Simpson's rule on the piecewise quadratic).
  static TimeFunction integrated(const TimeFunction& a, double t0);

  double value(double t) const;
  // int_0^t value(s) ds (velocity -> displacement), exact for the piecewise-linear table.
  double integral(double t) const;

 private:
  double table_value(double t) const;
  double table_integral(double t) const;
  std::vector<double> t_, v_;
  bool integrated_ = false;
  double t0_ = 0;
  std::vector<double> cum_;  // integrated: int_0^t_k of the table
};

}  // namespace fdem::fem
