// Mohr-Coulomb (Drucker-Prager plane-strain match) single material point, strain driven:
// elastic range, return to the yield surface in each regime, consistent tangent against
// finite differences, limit strength in shear, dilatancy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_solver.hpp"

using namespace fdem;
using namespace fdem::fem;

namespace {
MohrCoulombParams soil(double phi = 30, double psi = 10, double cutoff = -1) {
  MohrCoulombParams p;
  p.E = 2e7;
  p.nu = 0.3;
  p.rho = 2000;
  p.cohesion = 1e4;
  p.friction_deg = phi;
  p.dilatancy_deg = psi;
  p.tension_cutoff = cutoff;
  return p;
}
MaterialState isotropic(double p0) {
  MaterialState s;
  s.stress = Vec4(p0, p0, 0, p0);
  return s;
}
// dH from a Voigt strain increment (exx, eyy, gamma).
Mat2 grad(const Vec3& e) {
  Mat2 H;
  H << e[0], 0.5 * e[2], 0.5 * e[2], e[1];
  return H;
}
// Central finite-difference tangent d sigma / d (exx, eyy, gamma) around strain increment e.
Mat3 fd_tangent(const Material& m, const MaterialState& c, const Vec3& e, double h) {
  Mat3 T;
  MaterialState t;
  for (int j = 0; j < 3; ++j) {
    Vec3 ep = e, em = e;
    ep[j] += h;
    em[j] -= h;
    const Vec3 sp = m.update(grad(ep), c, t, false).stress;
    const Vec3 sm = m.update(grad(em), c, t, false).stress;
    T.col(j) = (sp - sm) / (2 * h);
  }
  return T;
}
void check_tangent(const MohrCoulomb& m, const MaterialState& c, const Vec3& e, int regime) {
  MaterialState t;
  const auto r = m.update(grad(e), c, t, true);
  ASSERT_EQ(t.regime, regime) << "strain increment " << e.transpose();
  const Mat3 fd = fd_tangent(m, c, e, 1e-7 * e.norm());
  const double scale = m.elastic_tangent().norm();
  std::printf("regime %d: |C - C_fd| / |C_el| = %.2e\n", regime, (r.tangent - fd).norm() / scale);
  EXPECT_LT((r.tangent - fd).norm(), 1e-5 * scale) << "analytic\n" << r.tangent << "\nfd\n" << fd;
}
}  // namespace

TEST(MohrCoulomb, ElasticRangeFollowsHooke) {
  const MohrCoulomb m(soil());
  const MaterialState c = isotropic(-1e5);
  MaterialState t;
  const Vec3 e(1e-5, -2e-5, 1e-5);
  const auto r = m.update(grad(e), c, t, true);
  EXPECT_EQ(t.regime, 0);
  const Vec3 expect = Vec3(-1e5, -1e5, 0) + m.elastic_tangent() * e;
  EXPECT_LT((r.stress - expect).norm(), 1e-9 * 1e5);
  EXPECT_LT((r.tangent - m.elastic_tangent()).norm(), 1e-9 * m.elastic_tangent().norm());
}

TEST(MohrCoulomb, ReturnMappingLandsOnTheYieldSurfaceInEveryRegime) {
  const MohrCoulomb m(soil(30, 10, 5e3));
  MaterialState t;
  // cone: shear from isotropic compression
  m.update(grad(Vec3(0, 0, 0.02)), isotropic(-1e5), t, false);
  EXPECT_EQ(t.regime, 1);
  EXPECT_NEAR(m.cone(t.stress), 0, 1e-8 * 1e5);
  EXPECT_LE(m.cutoff(t.stress), 1e-8 * 1e5);
  // cut-off: isotropic extension
  m.update(grad(Vec3(2e-4, 2e-4, 0)), isotropic(0), t, false);
  EXPECT_EQ(t.regime, 2);
  EXPECT_NEAR(m.cutoff(t.stress), 0, 1e-8 * 1e5);
  EXPECT_LE(m.cone(t.stress), 1e-8 * 1e5);
  // corner: extension with shear
  m.update(grad(Vec3(3e-3, 3e-3, 0.02)), isotropic(0), t, false);
  EXPECT_EQ(t.regime, 3);
  EXPECT_NEAR(m.cutoff(t.stress), 0, 1e-8 * 1e5);
  EXPECT_NEAR(m.cone(t.stress), 0, 1e-8 * 1e5);
  // apex (no explicit cut-off: the cut-off sits at the apex)
  const MohrCoulomb ma(soil(30, 10));
  ma.update(grad(Vec3(5e-3, 5e-3, 1e-3)), isotropic(0), t, false);
  EXPECT_EQ(t.regime, 3);
  EXPECT_NEAR(std::abs(t.stress[0] - t.stress[1]) + std::abs(t.stress[2]), 0, 1e-8 * 1e4);
  EXPECT_NEAR(t.stress[0], ma.xi() * 1e4 / ma.eta(), 1e-8 * 1e4);
}

TEST(MohrCoulomb, ConsistentTangentMatchesFiniteDifferences) {
  const MohrCoulomb m(soil(30, 10, 5e3));  // non-associated: unsymmetric tangent
  EXPECT_FALSE(m.symmetric_tangent());
  check_tangent(m, isotropic(-1e5), Vec3(1e-3, -4e-3, 0.02), 1);
  check_tangent(m, isotropic(-1e5), Vec3(0, 0, 0.01), 1);
  check_tangent(m, isotropic(0), Vec3(2e-4, 2.2e-4, 1e-5), 2);
  check_tangent(m, isotropic(0), Vec3(3e-3, 2e-3, 0.02), 3);
  check_tangent(m, isotropic(-1e5), Vec3(2e-5, 1e-5, 3e-5), 0);
  const MohrCoulomb tresca(soil(0, 0));
  EXPECT_TRUE(tresca.symmetric_tangent());
  check_tangent(tresca, isotropic(-5e4), Vec3(2e-3, -1e-3, 0.01), 1);
}

TEST(MohrCoulomb, TrescaShearStrengthIsCohesion) {
  // phi = 0: simple shear at zero volume change saturates at tau = c (plane strain, so
  // sigma_zz stays the mean stress and sqrt(J2) = tau).
  const MohrCoulomb m(soil(0, 0));
  MaterialState c = isotropic(-5e4), t;
  for (int i = 0; i < 50; ++i) {
    m.update(grad(Vec3(0, 0, 4e-4)), c, t, false);
    m.commit(t, c);
  }
  EXPECT_NEAR(c.stress[2], 1e4, 1e-8 * 1e4);
  EXPECT_NEAR(c.stress[0], -5e4, 1e-6);
}

TEST(MohrCoulomb, FrictionalShearStrengthAndZeroDilatancy) {
  // psi = 0: isochoric flow keeps p = p0 in an isochoric shear path, so tau -> xi c - eta p0;
  // plastic volumetric strain stays zero.
  const MohrCoulomb m(soil(30, 0));
  MaterialState c = isotropic(-1e5), t;
  for (int i = 0; i < 80; ++i) {
    m.update(grad(Vec3(0, 0, 5e-4)), c, t, false);
    m.commit(t, c);
  }
  EXPECT_NEAR(c.stress[2], m.xi() * 1e4 - m.eta() * (-1e5), 1e-7 * 1e5);
  EXPECT_NEAR(c.plastic_strain[0] + c.plastic_strain[1] + c.plastic_strain[3], 0, 1e-12);
  EXPECT_GT(c.eq_plastic_strain, 0.01);
}

TEST(MohrCoulomb, DilatancyAngleSetsPlasticVolumeChange) {
  // Cone return: d eps_p = dgam (n / sqrt2 + eta_bar / 3 I) -> tr / |dev| = sqrt2 eta_bar.
  const double psi = 20;
  const MohrCoulomb m(soil(30, psi));
  MaterialState t;
  m.update(grad(Vec3(0, 0, 0.01)), isotropic(-1e5), t, false);
  ASSERT_EQ(t.regime, 1);
  const Vec4& ep = t.plastic_strain;
  const double tr = ep[0] + ep[1] + ep[3];
  const double dxx = ep[0] - tr / 3, dyy = ep[1] - tr / 3, dzz = ep[3] - tr / 3;
  const double dev = std::sqrt(dxx * dxx + dyy * dyy + dzz * dzz + 2 * ep[2] * ep[2]);
  const double tp = std::tan(psi * kPi / 180);
  const double eta_bar = 3 * tp / std::sqrt(9 + 12 * tp * tp);
  EXPECT_NEAR(tr / dev, std::sqrt(2.0) * eta_bar, 1e-8);
}

TEST(MohrCoulomb, PlaneStrainMatchCoefficients) {
  // de Souza Neto et al. eq. 8.89; phi = 30 deg: tan = 1/sqrt3 -> sqrt(9 + 4) = sqrt13.
  const MohrCoulomb m(soil(30, 0));
  EXPECT_NEAR(m.eta(), 3 / std::sqrt(3.0) / std::sqrt(13.0), 1e-14);
  EXPECT_NEAR(m.xi(), 3 / std::sqrt(13.0), 1e-14);
}

namespace {
// Closed-form simple-shear response of the softening model with phi = 0 (docs/theory.md
// eq. 3.34): tau = G gamma up to c0, then tau = c0 + h (G gamma - c0) / (G + h) with
// h = H_c / sqrt 3 (kappa = gamma_p / sqrt 3 in simple shear), down to c_res.
double shear_closed_form(const MohrCoulombParams& p, double gamma) {
  const double G = p.E / (2 * (1 + p.nu)), h = p.softening_modulus / std::sqrt(3.0);
  if (G * gamma <= p.cohesion) return G * gamma;
  return std::max(p.residual_cohesion, p.cohesion + h * (G * gamma - p.cohesion) / (G + h));
}
MohrCoulombParams softening_soil() {
  MohrCoulombParams p = soil(0, 0);
  p.softening_modulus = -2e6;
  p.residual_cohesion = 4e3;
  return p;
}
}  // namespace

TEST(MohrCoulomb, SofteningFollowsTheClosedFormInSimpleShear) {
  const MohrCoulombParams p = softening_soil();
  const MohrCoulomb m(p);
  MaterialState c, t;
  double gamma = 0, worst = 0;
  for (int i = 0; i < 400; ++i) {
    const double dg = 2e-5;
    m.update(grad(Vec3(0, 0, dg)), c, t, false);
    gamma += dg;
    worst = std::max(worst, std::abs(t.stress[2] - shear_closed_form(p, gamma)));
    c = t;
  }
  std::printf("softening simple shear to gamma = %.3f: max |tau - closed form| = %.2e Pa\n", gamma,
              worst);
  EXPECT_NEAR(t.stress[2], p.residual_cohesion, 1e-9 * p.cohesion);  // the residual is reached
  EXPECT_LT(worst, 1e-9 * p.cohesion);
}

TEST(MohrCoulomb, SofteningTangentIsConsistent) {
  MohrCoulombParams p = soil(30, 10);
  p.softening_modulus = -5e5;
  const MohrCoulomb m(p);
  MaterialState c = isotropic(-1e5);
  MaterialState t;
  m.update(grad(Vec3(0, 0, 0.01)), c, t, false);  // yield and soften once
  ASSERT_EQ(t.regime, 1);
  ASSERT_LT(m.cohesion(t.eq_plastic_strain), p.cohesion);
  check_tangent(m, t, Vec3(1e-4, -2e-4, 3e-3), 1);
}

TEST(MohrCoulomb, SofteningRejectsBadParameters) {
  MohrCoulombParams p = soil(0, 0);
  p.softening_modulus = 1e5;
  EXPECT_THROW(MohrCoulomb{p}, InputError);
  p.softening_modulus = -1e9;  // steeper than -(G + K eta eta_bar) / (xi k)
  EXPECT_THROW(MohrCoulomb{p}, InputError);
  p.softening_modulus = -1e5;
  p.residual_cohesion = 2 * p.cohesion;
  EXPECT_THROW(MohrCoulomb{p}, InputError);
}

TEST(MohrCoulomb, OneElementSofteningResponseAndQuadraticNewton) {
  // One Q8 in simple shear: u_y = 0 everywhere, bottom fixed, top u_x = gamma_max t; the
  // reaction at the top is tau(gamma) of the closed form (up to gamma = 5e-3, before the
  // residual cohesion), Newton converges in few iterations (consistent tangent).
  const MohrCoulombParams p = softening_soil();
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  FeModel model(rectangle_mesh(rs), Integration::Default, {std::make_shared<MohrCoulomb>(p)});
  Loads loads;
  std::vector<int> all(model.n_nodes());
  for (int n = 0; n < model.n_nodes(); ++n) all[n] = n;
  loads.dirichlet.push_back({all, 1, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("bottom"), 0, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("top"), 0, false, TimeFunction::ramp(5e-3, 1)});
  NewtonOptions o;
  o.dt = 0.05;
  o.tol_residual = o.tol_displacement = 1e-10;
  NewtonSolver s(model, loads, o);
  double worst = 0;
  int most = 0;
  while (!s.finished()) {
    const auto r = s.step();
    most = std::max(most, r.iterations);
    double fx = 0;
    for (int n : model.mesh().node_sets.at("top")) fx += s.internal_force()[2 * n];
    worst = std::max(worst, std::abs(fx - shear_closed_form(p, 5e-3 * s.time())));
  }
  std::printf(
      "one-element softening: max |reaction - closed form| = %.2e Pa, at most %d iterations\n",
      worst, most);
  EXPECT_LT(worst, 1e-8 * p.cohesion);
  EXPECT_LE(most, 4);
}
