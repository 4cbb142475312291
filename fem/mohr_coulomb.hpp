#pragma once
// Elasto-plastic soil: Drucker-Prager matched to Mohr-Coulomb in plane strain, with
// non-associated flow (dilatancy angle), a tension cut-off on the mean stress, implicit
// (closest-point) return mapping and the consistent tangent. Perfect plasticity.
//
// Yield (de Souza Neto, Peric & Owen, Computational Methods for Plasticity, eq. 8.81):
//   f1 = sqrt(J2(s)) + eta p - xi c,   p = tr(sigma)/3 (tension positive)
// Plane-strain match to Mohr-Coulomb (ibid. eq. 8.89):
//   eta = 3 tan(phi) / sqrt(9 + 12 tan^2 phi),  xi = 3 / sqrt(9 + 12 tan^2 phi)
// Plastic potential g1 = sqrt(J2) + eta_bar p, eta_bar from the dilatancy angle psi as eta.
// Tension cut-off f2 = p - sigma_t, sigma_t <= xi c / eta (the cone apex); at the apex the
// cut-off and the cone meet, so the apex return is the corner return with radius 0.
// With phi = 0 the criterion is von Mises with sqrt(J2) = c, which in plane strain has the
// Tresca limit loads (Prandtl (2 + pi) c).
// MaterialState::regime after update(): 0 elastic, 1 cone, 2 cut-off, 3 corner/apex.
#include "fem/material.hpp"

namespace fdem::fem {

struct MohrCoulombParams {
  double E = 1e7, nu = 0.3, rho = 2000;
  double cohesion = 1e4;       // Pa
  double friction_deg = 30;    // phi
  double dilatancy_deg = 0;    // psi <= phi
  double tension_cutoff = -1;  // Pa, mean-stress cap; < 0: at the cone apex (none)
};

class MohrCoulomb final : public Material {
 public:
  explicit MohrCoulomb(const MohrCoulombParams& p);
  std::string name() const override { return "mohr_coulomb"; }
  MaterialResponse update(const Mat2& dH, const MaterialState& converged, MaterialState& trial,
                          bool want_tangent) const override;
  Mat3 elastic_tangent() const override;
  bool symmetric_tangent() const override { return eta_ == eta_bar_; }
  double density() const override { return prm_.rho; }
  double wave_modulus() const override { return K_ + 4.0 / 3.0 * G_; }

  // Yield function values of a stress (xx, yy, xy, zz): f1 (cone) and f2 (cut-off).
  double cone(const Vec4& stress) const;
  double cutoff(const Vec4& stress) const;
  double eta() const { return eta_; }
  double xi() const { return xi_; }
  double sigma_t() const { return sigma_t_; }

 private:
  MohrCoulombParams prm_;
  double K_, G_, eta_, xi_, eta_bar_, sigma_t_;
};

}  // namespace fdem::fem
