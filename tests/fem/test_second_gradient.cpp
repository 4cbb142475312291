// The mixed second-gradient element (docs/theory.md §3 "Second-gradient regularization"): patch
// test (uniform strain reproduced exactly, psi = grad u, no double stress), Newton iterations of an
// elastic problem equal to the local element's, convergence on a manufactured 1D boundary-layer
// problem, a vanishing modulus giving the local result, and the width of a shear band in a
// softening material against eq. 3.29, unchanged by two mesh refinements.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "fem/mohr_coulomb.hpp"
#include "fem/second_gradient.hpp"
#include "test_util.hpp"

using namespace fdem;
using namespace fdem::fem;

namespace {
NewtonOptions tight(double dt = 1) {
  NewtonOptions o;
  o.dt = dt;
  o.tol_residual = 1e-11;
  o.tol_displacement = 1e-11;
  return o;
}

// Distorted 4 x 3 Q8 patch with a linear displacement imposed on its boundary.
struct Patch {
  Mesh mesh;
  std::vector<bool> boundary;
  Patch() {
    RectangleSpec rs;
    rs.type = ElementType::Q8;
    rs.lx = 2;
    rs.ly = 1.5;
    rs.nx = 4;
    rs.ny = 3;
    mesh = rectangle_mesh(rs);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> d(-0.1, 0.1);
    boundary.assign(mesh.n_nodes(), false);
    for (auto& [name, s] : mesh.node_sets)
      for (int n : s) boundary[n] = true;
    for (int n = 0; n < mesh.n_nodes(); ++n)
      if (!boundary[n]) mesh.nodes[n] += Vec2(d(rng) * 0.5, d(rng) * 0.5);
  }
  static Vec2 exact(const Vec2& x) {
    return {1e-3 + 2e-3 * x[0] - 1e-3 * x[1], -2e-3 + 0.5e-3 * x[0] + 3e-3 * x[1]};
  }
  Loads loads(const Mesh& m) const {
    Loads l;
    for (int n = 0; n < m.n_nodes(); ++n)
      if (boundary[n])
        for (int k = 0; k < 2; ++k)
          l.dirichlet.push_back({{n}, k, false, TimeFunction::constant(exact(m.nodes[n])[k])});
    return l;
  }
};
}  // namespace

TEST(SecondGradient, PatchTestReproducesUniformStrainWithPsiEqualGradU) {
  Patch p;
  const double E = 200, nu = 0.3;
  auto mat = std::make_shared<LinearElastic>(E, nu, 1.0);
  FeModel model(p.mesh, Integration::Default, {mat});
  const SecondGradient sg(model, {E * 0.05 * 0.05});
  NewtonSolver s(model, p.loads(model.mesh()), tight(), &sg);
  s.run();
  const auto u = s.displacement();
  for (int n = 0; n < model.n_nodes(); ++n) {
    const Vec2 ue = Patch::exact(model.mesh().nodes[n]);
    EXPECT_NEAR(u[2 * n], ue[0], 1e-13);
    EXPECT_NEAR(u[2 * n + 1], ue[1], 1e-13);
  }
  const Eigen::Vector4d H(2e-3, -1e-3, 0.5e-3, 3e-3);  // psi_11, psi_12, psi_21, psi_22
  double psi_err = 0, grad_psi = 0, lam = 0;
  for (int e = 0; e < model.n_elements(); ++e) {
    for (int g = 0; g < model.ngp(e); ++g) {
      psi_err =
          std::max(psi_err, (sg.relaxed_gradient(s.unknowns(), e, g) - H).cwiseAbs().maxCoeff());
      for (double v : sg.relaxed_gradient_gradient(s.unknowns(), e, g))
        grad_psi = std::max(grad_psi, std::abs(v));
    }
    lam = std::max(lam, sg.multiplier(s.unknowns(), e).cwiseAbs().maxCoeff());
  }
  std::printf("patch: max |psi - grad u| = %.2e, max |grad psi| = %.2e, max |lambda| = %.2e\n",
              psi_err, grad_psi, lam);
  EXPECT_LT(psi_err, 1e-13);
  EXPECT_LT(grad_psi, 1e-12);
  EXPECT_LT(lam, 1e-11 * E * 1e-3);
  const Vec3 sig = mat->elastic_tangent() * Vec3(2e-3, 3e-3, -0.5e-3);
  for (const auto& st : s.states())
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(st.stress[k], sig[k], 1e-12 * E);
}

TEST(SecondGradient, ElasticNewtonIterationsEqualTheLocalElements) {
  // A cantilever under gravity: a non-uniform field, so the double stress works.
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  rs.lx = 4;
  rs.ly = 1;
  rs.nx = 8;
  rs.ny = 2;
  auto mat = std::make_shared<LinearElastic>(1e3, 0.3, 1.0);
  FeModel model(rectangle_mesh(rs), Integration::Default, {mat});
  Loads loads;
  for (int k = 0; k < 2; ++k)
    loads.dirichlet.push_back(
        {model.mesh().node_sets.at("left"), k, false, TimeFunction::constant(0)});
  loads.gravity = Vec2(0, -1);
  const SecondGradient sg(model, {1e3 * 0.2 * 0.2});
  NewtonSolver local(model, loads, tight()), mixed(model, loads, tight(), &sg);
  const auto rl = local.step(), rm = mixed.step();
  std::printf("elastic: local %d iterations (|R| %.1e), second gradient %d (|R| %.1e)\n",
              rl.iterations, rl.residual, rm.iterations, rm.residual);
  EXPECT_EQ(rm.iterations, rl.iterations);
  EXPECT_LE(rm.residual, 1e-11);
  // The internal length stiffens the beam: a smaller tip deflection.
  const int tip = model.mesh().node_sets.at("right").back();
  EXPECT_LT(std::abs(mixed.displacement()[2 * tip + 1]),
            std::abs(local.displacement()[2 * tip + 1]));
}

namespace {
// 1D shear layer 0 <= y <= L (docs/theory.md eq. 3.30): u_y = 0 at every node, u_x = 0 at
// y = 0 and y = L, body force b along x (gravity); with natural double-force conditions the
// exact solution has boundary layers of width l = sqrt(D / G):
//   u = b / (2G) y (L - y) - b l^2 / G (1 - cosh((y - L/2) / l) / cosh(L / (2 l))).
struct Layer {
  double L = 1, G = 1, l = 0.1, b = 1;
  double u(double y) const {
    return b / (2 * G) * y * (L - y) -
           b * l * l / G * (1 - std::cosh((y - L / 2) / l) / std::cosh(L / (2 * l)));
  }
};

double layer_error(int ny) {
  const Layer ex;
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  rs.lx = 1.0 / ny;
  rs.ly = ex.L;
  rs.nx = 1;
  rs.ny = ny;
  const double nu = 0.25;
  auto mat = std::make_shared<LinearElastic>(2 * ex.G * (1 + nu), nu, ex.b);
  FeModel model(rectangle_mesh(rs), Integration::Default, {mat});
  Loads loads;
  std::vector<int> all(model.n_nodes());
  for (int n = 0; n < model.n_nodes(); ++n) all[n] = n;
  loads.dirichlet.push_back({all, 1, false, TimeFunction::constant(0)});
  for (const char* side : {"bottom", "top"})
    loads.dirichlet.push_back(
        {model.mesh().node_sets.at(side), 0, false, TimeFunction::constant(0)});
  loads.gravity = Vec2(1, 0);
  const SecondGradient sg(model, {ex.G * ex.l * ex.l});
  NewtonSolver s(model, loads, tight(), &sg);
  s.run();
  const auto [err, norm] = test::l2_error(model.mesh(), s.displacement(),
                                          [&](const Vec2& p) { return Vec2(ex.u(p[1]), 0); });
  return err / norm;
}
}  // namespace

TEST(SecondGradient, ManufacturedBoundaryLayerConverges) {
  const int ny[3] = {8, 16, 32};
  double e[3];
  for (int i = 0; i < 3; ++i) e[i] = layer_error(ny[i]);
  const double r1 = std::log2(e[0] / e[1]), r2 = std::log2(e[1] / e[2]);
  std::printf("boundary layer: L2 errors %.3e %.3e %.3e, rates %.2f %.2f\n", e[0], e[1], e[2], r1,
              r2);
  EXPECT_LT(e[2], 1e-3);
  EXPECT_GT(r2, 1.9);
}

TEST(SecondGradient, VanishingModulusGivesTheLocalResult) {
  // A Mohr-Coulomb block squeezed between rough plates: plastic and non-uniform.
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  rs.lx = 2;
  rs.ly = 1;
  rs.nx = 6;
  rs.ny = 3;
  MohrCoulombParams mp;
  mp.E = 2e7;
  mp.nu = 0.3;
  mp.cohesion = 1e4;
  mp.friction_deg = 30;
  FeModel model(rectangle_mesh(rs), Integration::Default, {std::make_shared<MohrCoulomb>(mp)});
  Loads loads;
  for (int k = 0; k < 2; ++k)
    loads.dirichlet.push_back(
        {model.mesh().node_sets.at("bottom"), k, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("top"), 0, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("top"), 1, false, TimeFunction::ramp(-4e-3, 1)});
  NewtonOptions o = tight(0.1);
  o.tol_residual = o.tol_displacement = 1e-10;
  const double h = 1.0 / 3;
  const SecondGradient sg(model, {1e-10 * mp.E * h * h});
  NewtonSolver local(model, loads, o), mixed(model, loads, o, &sg);
  local.run();
  mixed.run();
  double du = 0, un = 0;
  for (std::size_t d = 0; d < local.displacement().size(); ++d) {
    du = std::max(du, std::abs(local.displacement()[d] - mixed.displacement()[d]));
    un = std::max(un, std::abs(local.displacement()[d]));
  }
  int plastic = 0;
  for (const auto& st : local.states()) plastic += st.regime != 0;
  std::printf("D = 1e-10 E h^2: max |u_sg - u_local| / max |u| = %.2e (%d plastic points)\n",
              du / un, plastic);
  EXPECT_GT(plastic, 0);
  EXPECT_LT(du / un, 1e-8);
}

namespace {
// Softening shear layer (docs/theory.md eq. 3.28): 0 <= y <= 1, u_y = 0 everywhere,
// u_x = 0 at the bottom and U t at the top; Mohr-Coulomb with phi = 0 (von Mises,
// tau_y = c) and linear cohesion softening chosen so that the elasto-plastic shear modulus
// is H = -0.1 G; the elements within 0.05 of y = 0.5 are 2 % weaker (the band's seed).
// Returns the width of the band from the second moment of the plastic-strain increment
// from t = 0.75 to 0.9 (the peak is at t = 0.625; eq. 3.31).
struct BandRun {
  double width = 0;
  double mean = 0;
};
constexpr double kG = 1, kH = -0.1, kC0 = 0.01;

BandRun band_run(int ny, double sg_modulus) {
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  rs.lx = 1.0 / 20;
  rs.ly = 1;
  rs.nx = 1;
  rs.ny = ny;
  const double nu = 0.3;
  const double h_gp = kG * kH / (kG - kH);  // plastic modulus d tau / d gamma_p
  MohrCoulombParams mp;
  mp.E = 2 * kG * (1 + nu);
  mp.nu = nu;
  mp.cohesion = kC0;
  mp.friction_deg = 0;
  mp.softening_modulus = std::sqrt(3.0) * h_gp;  // kappa = gamma_p / sqrt 3 in simple shear
  MohrCoulombParams weak = mp;
  weak.cohesion = 0.98 * kC0;
  Mesh mesh = rectangle_mesh(rs);
  std::vector<int> which(mesh.n_elements(), 0);
  for (int e = 0; e < mesh.n_elements(); ++e) {
    double yc = 0;
    for (int a = 0; a < 4; ++a) yc += 0.25 * mesh.nodes[mesh.element(e)[a]][1];
    if (std::abs(yc - 0.5) < 0.05) which[e] = 1;
  }
  FeModel model(std::move(mesh), Integration::Default,
                {std::make_shared<MohrCoulomb>(mp), std::make_shared<MohrCoulomb>(weak)}, which);
  Loads loads;
  std::vector<int> all(model.n_nodes());
  for (int n = 0; n < model.n_nodes(); ++n) all[n] = n;
  loads.dirichlet.push_back({all, 1, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("bottom"), 0, false, TimeFunction::constant(0)});
  loads.dirichlet.push_back(
      {model.mesh().node_sets.at("top"), 0, false, TimeFunction::ramp(0.016, 1)});
  NewtonOptions o;
  o.dt = 0.025;
  o.t_end = 0.9;
  o.tol_residual = o.tol_displacement = 1e-9;
  std::unique_ptr<SecondGradient> sg;
  if (sg_modulus > 0) sg = std::make_unique<SecondGradient>(model, SecondGradientLaw{sg_modulus});
  NewtonSolver s(model, loads, o, sg.get());
  std::vector<double> k0;
  while (!s.finished()) {
    s.step();
    if (k0.empty() && s.time() >= 0.75 - 1e-9)
      for (const auto& st : s.states()) k0.push_back(st.eq_plastic_strain);
  }
  double m0 = 0, m1 = 0, m2 = 0;
  for (int k = 0; k < model.n_points(); ++k) {
    const int e = model.point_element(k);
    const double dk = s.states()[k].eq_plastic_strain - k0[k];
    const double w = dk * model.wdet(k), y = model.point(e, k - model.first_point(e))[1];
    m0 += w;
    m1 += w * y;
    m2 += w * y * y;
  }
  BandRun r;
  r.mean = m1 / m0;
  // eq. 3.31: the band's profile has the standard deviation band_deviation_ratio x w.
  r.width = std::sqrt(m2 / m0 - r.mean * r.mean) / band_deviation_ratio(kH, kG);
  return r;
}
}  // namespace

TEST(SecondGradient, ShearBandWidthMatchesTheAnalyticalSolutionOnThreeMeshes) {
  const double w = 0.4;
  const double phase = kPi - std::atan(std::sqrt(std::abs(kH) / kG));
  const double D = std::abs(kH) * std::pow(w / (2 * phase), 2);  // eq. 3.29 solved for D
  ASSERT_NEAR(band_width({D}, kH, kG), w, 1e-14);
  // The rigid-plastic limit 2 pi sqrt(D / |H|) and its (1 + cos) profile.
  ASSERT_NEAR(band_width({D}, kH, 1e12 * kG), 2 * kPi * std::sqrt(D / std::abs(kH)), 1e-6 * w);
  ASSERT_NEAR(band_deviation_ratio(kH, 1e12 * kG), std::sqrt(1.0 / 12 - 1 / (2 * kPi * kPi)), 1e-6);
  double widths[3];
  const int ny[3] = {20, 40, 80};
  for (int i = 0; i < 3; ++i) {
    const BandRun r = band_run(ny[i], D);
    widths[i] = r.width;
    std::printf(
        "second gradient, %d elements: band width %.4f (analytical %.4f, %+.1f %%), centre %.4f\n",
        ny[i], r.width, w, 100 * (r.width / w - 1), r.mean);
    EXPECT_NEAR(r.mean, 0.5, 0.01);
  }
  // w / h = 8, 16, 32: the error falls with the element size (second order), the band
  // centre stays on the seed.
  EXPECT_NEAR(widths[0] / w, 1, 0.10);
  EXPECT_NEAR(widths[1] / w, 1, 0.03);
  EXPECT_NEAR(widths[2] / w, 1, 0.03);
  EXPECT_NEAR(widths[1] / widths[0], 1, 0.10);
  EXPECT_NEAR(widths[2] / widths[1], 1, 0.04);
}

TEST(SecondGradient, DisplacementControlFollowsTheLinearResponse) {
  // Indirect displacement control (weights on the displacement dofs only) of the tip of an
  // elastic second-gradient cantilever: u(t) = t u(1) of the load-controlled run.
  RectangleSpec rs;
  rs.type = ElementType::Q8;
  rs.lx = 4;
  rs.ly = 1;
  rs.nx = 8;
  rs.ny = 2;
  auto mat = std::make_shared<LinearElastic>(1e3, 0.3, 1.0);
  FeModel model(rectangle_mesh(rs), Integration::Default, {mat});
  Loads loads;
  for (int k = 0; k < 2; ++k)
    loads.dirichlet.push_back(
        {model.mesh().node_sets.at("left"), k, false, TimeFunction::constant(0)});
  EdgeLoad tip;
  tip.kind = EdgeLoad::Kind::Traction;
  tip.edges = model.mesh().edge_sets.at("right");
  tip.traction = Vec2(0, -1);
  tip.scale = TimeFunction::ramp(1, 1);
  loads.edge_loads.push_back(tip);
  const SecondGradient sg(model, {1e3 * 0.2 * 0.2});
  NewtonSolver ref(model, loads, tight(), &sg);
  ref.run();
  NewtonOptions o = tight(0.1);
  o.t_end = 10;
  const auto& right = model.mesh().node_sets.at("right");
  o.control_weights.assign(model.n_dofs(), 0.0);
  for (int n : right) o.control_weights[2 * n + 1] = 1.0 / right.size();
  double q1 = 0;
  for (int n : right) q1 += ref.displacement()[2 * n + 1] / right.size();
  o.control_increment = 0.2 * q1;
  o.control_end = 0.5 * q1;
  NewtonSolver s(model, loads, o, &sg);
  s.run();
  double err = 0, un = 0;
  for (int d = 0; d < model.n_dofs(); ++d) {
    err = std::max(err, std::abs(s.displacement()[d] - s.time() * ref.displacement()[d]));
    un = std::max(un, std::abs(ref.displacement()[d]));
  }
  std::printf("controlled to q = %.4g (t = %.6f): max |u - t u(1)| / max |u(1)| = %.2e\n",
              s.control_value(), s.time(), err / un);
  EXPECT_GT(s.time(), 0.49);  // the run ends once q passes control_end
  EXPECT_LT(err / un, 1e-8);
}
