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

  double value(double t) const;
  // int_0^t value(s) ds (velocity -> displacement), exact for the piecewise-linear table.
  double integral(double t) const;

 private:
  std::vector<double> t_, v_;
};

}  // namespace fdem::fem
