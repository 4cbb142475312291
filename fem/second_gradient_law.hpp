#pragma once
// Elastic second-gradient law (docs/theory.md §3 "Second-gradient regularization", eq. 3.23): the
// double stress is Sigma_ijk = D psi_ij,k, one modulus D (Chambon, Caillerie & Matsushima 2001; the
// simplified isotropic law of Matsushima, Chambon & Caillerie 2002, IJNME 54:499). It is
// added to any first-gradient material: that material still gives sigma(grad u) and its
// tangent; the second-gradient part is linear and the same everywhere.
#include <array>

namespace fdem::fem {

struct SecondGradientLaw {
  double modulus = 0;  // D, N (stress x length^2)
};

// Sigma_ijk (index 4i + 2j + k) of psi_ij,k (same index), eq. 3.23.
inline std::array<double, 8> double_stress(const SecondGradientLaw& law,
                                           const std::array<double, 8>& grad_psi) {
  std::array<double, 8> s{};
  for (int k = 0; k < 8; ++k) s[k] = law.modulus * grad_psi[k];
  return s;
}

// Internal length l = sqrt(D / E) of a modulus D next to a first-gradient modulus E
// (eq. 3.24).
double internal_length(const SecondGradientLaw& law, double E);
// Width of the 1D shear band of a material whose elasto-plastic shear modulus softens
// linearly at H < 0 and which unloads elastically with shear modulus G outside the band:
// w = 2 (pi - atan sqrt(|H| / G)) sqrt(D / |H|) (eq. 3.29; 2 pi sqrt(D / |H|) for G -> inf).
double band_width(const SecondGradientLaw& law, double H, double G);
// Standard deviation / width of that band's plastic-strain increment profile,
// cos(k y) - cos(theta) on |k y| <= theta = k w / 2 (eq. 3.31; 0.18076 for G -> inf).
double band_deviation_ratio(double H, double G);

}  // namespace fdem::fem
