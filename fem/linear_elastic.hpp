#pragma once
// Isotropic linear elasticity, plane strain or plane stress.
#include "fem/material.hpp"

namespace fdem::fem {

class LinearElastic final : public Material {
 public:
  LinearElastic(double E, double nu, double rho, PlaneMode mode = PlaneMode::Strain);
  std::string name() const override { return "elastic"; }
  MaterialResponse update(const Mat2& dH, const MaterialState& converged, MaterialState& trial,
                          bool want_tangent) const override;
  Mat3 elastic_tangent() const override { return C_; }
  bool is_linear_elastic() const override { return true; }
  double density() const override { return rho_; }
  double wave_modulus() const override;
  double E() const { return E_; }
  double nu() const { return nu_; }
  PlaneMode mode() const { return mode_; }

 private:
  double E_, nu_, rho_;
  PlaneMode mode_;
  Mat3 C_;  // Voigt (xx, yy, gamma_xy)
};

}  // namespace fdem::fem
