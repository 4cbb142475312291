#include "fem/mohr_coulomb.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace fdem::fem {
namespace {
using Vec4M = Eigen::Vector4d;  // Mandel order: xx, yy, zz, sqrt2 xy
using Mat4 = Eigen::Matrix4d;
const double kS2 = std::sqrt(2.0);

Vec4M to_mandel(const Vec4& v) { return {v[0], v[1], v[3], kS2 * v[2]}; }
Vec4 state_from_mandel(const Vec4M& m) { return {m[0], m[1], m[3] / kS2, m[2]}; }
const Vec4M kOne(1, 1, 1, 0);

double match_eta(double deg) {
  const double t = std::tan(deg * kPi / 180);
  return 3 * t / std::sqrt(9 + 12 * t * t);
}
double match_xi(double deg) {
  const double t = std::tan(deg * kPi / 180);
  return 3 / std::sqrt(9 + 12 * t * t);
}
// Voigt (xx, yy, gamma_xy) in-plane block of a Mandel 4x4 operator.
Mat3 to_voigt(const Mat4& D) {
  const int idx[3] = {0, 1, 3};
  const double sc[3] = {1, 1, 1 / kS2};
  Mat3 C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C(r, c) = sc[r] * D(idx[r], idx[c]) * sc[c];
  return C;
}
}  // namespace

MohrCoulomb::MohrCoulomb(const MohrCoulombParams& p) : prm_(p) {
  K_ = p.E / (3 * (1 - 2 * p.nu));
  G_ = p.E / (2 * (1 + p.nu));
  eta_ = match_eta(p.friction_deg);
  xi_ = match_xi(p.friction_deg);
  eta_bar_ = match_eta(p.dilatancy_deg);
  const double apex = eta_ > 0 ? xi_ * p.cohesion / eta_ : std::numeric_limits<double>::infinity();
  sigma_t_ = p.tension_cutoff < 0 ? apex : std::min(p.tension_cutoff, apex);
  kappa_rate_ = std::sqrt(1.0 / 3.0 + 2.0 * eta_bar_ * eta_bar_ / 9.0);
  if (!(p.softening_modulus <= 0))
    throw InputError("mohr_coulomb: softening_modulus must be <= 0 (got " +
                     std::to_string(p.softening_modulus) + ")");
  if (!(p.residual_cohesion >= 0 && p.residual_cohesion <= p.cohesion))
    throw InputError(
        "mohr_coulomb: residual_cohesion must be in [0, cohesion = " + std::to_string(p.cohesion) +
        "] (got " + std::to_string(p.residual_cohesion) + ")");
  // eq. 3.33: the local return needs a positive denominator (softening not too steep).
  if (!(G_ + K_ * eta_ * eta_bar_ + xi_ * kappa_rate_ * p.softening_modulus > 0))
    throw InputError("mohr_coulomb: softening_modulus " + std::to_string(p.softening_modulus) +
                     " is too steep; it must exceed -(G + K eta eta_bar) / (xi k) = " +
                     std::to_string(-(G_ + K_ * eta_ * eta_bar_) / (xi_ * kappa_rate_)) + " Pa");
}

double MohrCoulomb::cohesion(double kappa) const {
  return std::max(prm_.residual_cohesion, prm_.cohesion + prm_.softening_modulus * kappa);
}

Mat3 MohrCoulomb::elastic_tangent() const {
  const double lam = K_ - 2.0 / 3.0 * G_;
  Mat3 C;
  C << lam + 2 * G_, lam, 0, lam, lam + 2 * G_, 0, 0, 0, G_;
  return C;
}

double MohrCoulomb::cone(const Vec4& stress) const {
  const Vec4M s = to_mandel(stress);
  const double p = (s[0] + s[1] + s[2]) / 3;
  const Vec4M dev = s - p * kOne;
  return dev.norm() / kS2 + eta_ * p - xi_ * prm_.cohesion;
}
double MohrCoulomb::cutoff(const Vec4& stress) const {
  return (stress[0] + stress[1] + stress[3]) / 3 - sigma_t_;
}

MaterialResponse MohrCoulomb::update(const Mat2& dH, const MaterialState& conv,
                                     MaterialState& trial, bool want_tangent) const {
  const Vec3 de3 = strain_increment(dH);
  const Vec4M de(de3[0], de3[1], 0.0, kS2 * de3[2]);  // plane strain: deps_zz = 0
  const Mat4 Idev = Mat4::Identity() - kOne * kOne.transpose() / 3.0;
  // Elastic predictor from the converged stress (allows initial/geostatic stress).
  const Vec4M s_conv = to_mandel(conv.stress);
  const Vec4M sig_tr = s_conv + K_ * kOne * kOne.dot(de) + 2 * G_ * (Idev * de);
  const double p_tr = (sig_tr[0] + sig_tr[1] + sig_tr[2]) / 3;
  const Vec4M s_tr = sig_tr - p_tr * kOne;
  const double a = s_tr.norm();  // ||s*||, sqrt(J2*) = a / sqrt 2
  const double q_tr = a / kS2;
  // Cohesion of the converged state (eq. 3.32) and the cut-off it implies.
  const double c = cohesion(conv.eq_plastic_strain);
  double sigma_t = sigma_t_;
  if (c != prm_.cohesion && eta_ > 0)
    sigma_t =
        prm_.tension_cutoff < 0 ? xi_ * c / eta_ : std::min(prm_.tension_cutoff, xi_ * c / eta_);
  // Softening slope of this step: none once the residual cohesion is reached.
  double Hc = c > prm_.residual_cohesion ? prm_.softening_modulus : 0.0;
  const double tol = 1e-12 * (std::abs(xi_ * c) + std::abs(p_tr) + q_tr + 1e-300);
  const double f1 = q_tr + eta_ * p_tr - xi_ * c;
  const double f2 = p_tr - sigma_t;
  const Vec4M n = a > 0 ? Vec4M(s_tr / a) : Vec4M::Zero();

  int regime = 0;
  double p = p_tr, q = q_tr, dgam = 0;
  if (f1 > tol || f2 > tol) {
    bool done = false;
    if (f1 > tol) {  // return to the cone (eq. 3.33: dgam = f1 / (G + K eta eta_bar + xi k H_c))
      dgam = f1 / (G_ + K_ * eta_ * eta_bar_ + xi_ * kappa_rate_ * Hc);
      if (Hc != 0 && c + Hc * kappa_rate_ * dgam < prm_.residual_cohesion) {
        // The step reaches the residual cohesion: return to the residual cone.
        Hc = 0;
        dgam = (q_tr + eta_ * p_tr - xi_ * prm_.residual_cohesion) / (G_ + K_ * eta_ * eta_bar_);
      }
      const double qq = q_tr - G_ * dgam, pp = p_tr - K_ * eta_bar_ * dgam;
      if (qq >= 0 && pp <= sigma_t + tol) {
        p = pp;
        q = qq;
        regime = 1;
        done = true;
      }
    }
    if (!done && f2 > tol && q_tr + eta_ * sigma_t - xi_ * c <= tol) {
      p = sigma_t;
      q = q_tr;
      regime = 2;
      done = true;  // cut-off: p = sigma_t, s = s*
    }
    if (!done) {  // corner of cone and cut-off (the apex if the radius is zero)
      p = sigma_t;
      q = std::max(0.0, xi_ * c - eta_ * sigma_t);
      dgam = (q_tr - q) / G_;
      regime = 3;
    }
  }
  const Vec4M sig = (a > 0 ? Vec4M(s_tr * (q / q_tr)) : Vec4M::Zero()) + p * kOne;

  trial = conv;
  Vec4M eps = to_mandel(conv.strain) + de;
  trial.strain = state_from_mandel(eps);
  trial.stress = state_from_mandel(sig);
  if (regime) {
    const Vec4M dsig = sig - s_conv;
    const double dp = (dsig[0] + dsig[1] + dsig[2]) / 3;
    const Vec4M de_el = (dsig - dp * kOne) / (2 * G_) + dp / (3 * K_) * kOne;
    const Vec4M dep = de - de_el;
    trial.plastic_strain = state_from_mandel(to_mandel(conv.plastic_strain) + dep);
    trial.eq_plastic_strain += std::sqrt(2.0 / 3.0) * dep.norm();
  }
  trial.regime = regime;

  MaterialResponse r;
  r.stress = trial.stress.head<3>();
  if (want_tangent) {
    Mat4 D;
    switch (regime) {
      case 0:
        D = K_ * kOne * kOne.transpose() + 2 * G_ * Idev;
        break;
      case 1: {
        const Vec4M u = kS2 * G_ * n + K_ * eta_bar_ * kOne;
        const Vec4M v = kS2 * G_ * n + K_ * eta_ * kOne;
        D = K_ * kOne * kOne.transpose() + 2 * G_ * (1 - kS2 * G_ * dgam / a) * Idev +
            2 * kS2 * G_ * G_ * dgam / a * n * n.transpose() -
            u * v.transpose() / (G_ + K_ * eta_ * eta_bar_ + xi_ * kappa_rate_ * Hc);
        break;
      }
      case 2:
        D = 2 * G_ * Idev;
        break;
      default:
        D = a > 0 ? Mat4(kS2 * q * 2 * G_ / a * (Idev - n * n.transpose())) : Mat4(Mat4::Zero());
    }
    r.tangent = to_voigt(D);
  }
  r.ok = std::isfinite(sig.sum());
  return r;
}

}  // namespace fdem::fem
