#include "fem/second_gradient_law.hpp"

#include <cmath>

#include "core/types.hpp"

namespace fdem::fem {

double internal_length(const SecondGradientLaw& law, double E) {
  return std::sqrt(law.modulus / E);
}

namespace {
// Half the phase of the band, theta = k w / 2 in (pi/2, pi]: tan theta = -sqrt(|H| / G)
// (eq. 3.29).
double band_phase(double H, double G) { return kPi - std::atan(std::sqrt(std::abs(H) / G)); }
}  // namespace

double band_width(const SecondGradientLaw& law, double H, double G) {
  return 2 * band_phase(H, G) * std::sqrt(law.modulus / std::abs(H));
}

// eq. 3.31: with s = 2 y / w, f = cos(theta s) - cos(theta); <s^2> = int s^2 f / int f.
double band_deviation_ratio(double H, double G) {
  const double t = band_phase(H, G), c = std::cos(t), sn = std::sin(t);
  const double num = sn / t + 2 * c / (t * t) - 2 * sn / (t * t * t) - c / 3;
  const double den = sn / t - c;
  return 0.5 * std::sqrt(num / den);
}

}  // namespace fdem::fem
