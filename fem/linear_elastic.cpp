#include "fem/linear_elastic.hpp"

namespace fdem::fem {

LinearElastic::LinearElastic(double E, double nu, double rho, PlaneMode mode)
    : E_(E), nu_(nu), rho_(rho), mode_(mode) {
  C_.setZero();
  if (mode == PlaneMode::Strain) {
    // sigma = lambda tr(eps) I + 2 mu eps, eps_zz = 0
    const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
    C_ << lam + 2 * mu, lam, 0, lam, lam + 2 * mu, 0, 0, 0, mu;
  } else {
    // sigma_zz = 0: C = E / (1 - nu^2) [1 nu 0; nu 1 0; 0 0 (1 - nu) / 2]
    const double f = E / (1 - nu * nu);
    C_ << f, f * nu, 0, f * nu, f, 0, 0, 0, f * (1 - nu) / 2;
  }
}

double LinearElastic::wave_modulus() const {
  return mode_ == PlaneMode::Strain ? C_(0, 0) : E_ / (1 - nu_ * nu_);
}

MaterialResponse LinearElastic::update(const Mat2& dH, const MaterialState& conv,
                                       MaterialState& trial, bool want_tangent) const {
  const Vec3 de = strain_increment(dH);
  trial = conv;
  trial.strain[0] += de[0];
  trial.strain[1] += de[1];
  trial.strain[2] += de[2];
  const Vec3 dsig = C_ * Vec3(de[0], de[1], 2 * de[2]);
  trial.stress[0] += dsig[0];
  trial.stress[1] += dsig[1];
  trial.stress[2] += dsig[2];
  if (mode_ == PlaneMode::Strain) {
    trial.stress[3] += nu_ * (dsig[0] + dsig[1]);  // sigma_zz = nu (sxx + syy)
  } else {
    trial.strain[3] += -nu_ / (1 - nu_) * (de[0] + de[1]);
  }
  MaterialResponse r;
  r.stress = trial.stress.head<3>();
  if (want_tangent) r.tangent = C_;
  return r;
}

}  // namespace fdem::fem
