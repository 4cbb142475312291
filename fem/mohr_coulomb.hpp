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
//
// Softening (docs/theory.md §3 "Mohr–Coulomb softening"): the cohesion may decrease linearly with
// the accumulated plastic strain kappa = eq_plastic_strain = sum sqrt(2/3 deps_p:deps_p) down to a
// residual value, c(kappa) = max(c_res, c0 + H_c kappa) with H_c <= 0 (eq. 3.32). The cone return
// and its tangent are then consistent (eq. 3.33); the cut-off and corner returns use the
// cohesion of the converged state. H_c = 0 (the default) is perfect plasticity, as before.
#include "fem/material.hpp"

namespace fdem::fem {

struct MohrCoulombParams {
  double E = 1e7, nu = 0.3, rho = 2000;
  double cohesion = 1e4;         // Pa
  double friction_deg = 30;      // phi
  double dilatancy_deg = 0;      // psi <= phi
  double tension_cutoff = -1;    // Pa, mean-stress cap; < 0: at the cone apex (none)
  double softening_modulus = 0;  // H_c = dc / dkappa, Pa, <= 0 (eq. 3.32)
  double residual_cohesion = 0;  // c_res, Pa, in [0, cohesion]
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
  // Cohesion at accumulated plastic strain kappa (eq. 3.32).
  double cohesion(double kappa) const;
  // dkappa / dgamma on the cone: sqrt(1/3 + 2 eta_bar^2 / 9) (eq. 3.33).
  double kappa_rate() const { return kappa_rate_; }

 private:
  MohrCoulombParams prm_;
  double K_, G_, eta_, xi_, eta_bar_, sigma_t_, kappa_rate_;
};

}  // namespace fdem::fem
