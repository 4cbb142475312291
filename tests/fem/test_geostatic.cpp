// Geostatic start (docs/theory.md eq. 3.36): a level elastic block on a fixed base with
// rollers on its sides, under gravity. Closed form (plane strain, lateral strain zero):
//   sigma_v = -rho g (H - y),  sigma_h = K0 sigma_v,  K0 = nu / (1 - nu).
// Checked on element averages (exact for the linear variation; 1e-6 of rho g H), then the
// explicit run started from that state stays at rest (kinetic energy < 1e-12 of the strain
// energy over 2000 steps), also with the sides released to absorbing dashpots carrying the
// geostatic reactions; a start from the stress-free state is the sanity check (it jolts).
#include <gtest/gtest.h>

#include <cmath>

#include "fem/geostatic.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"

using namespace fdem;
using namespace fdem::fem;

namespace {
constexpr double kE = 5e8, kNu = 0.3, kRho = 2200, kG = 9.81, kH = 10, kL = 20;

std::unique_ptr<FeModel> block(std::shared_ptr<const Material> mat) {
  RectangleSpec rs;
  rs.lx = kL;
  rs.ly = kH;
  rs.nx = 8;
  rs.ny = 10;
  return std::make_unique<FeModel>(rectangle_mesh(rs), Integration::Default,
                                   std::vector<std::shared_ptr<const Material>>{mat});
}

// Base fixed, sides on rollers (x held); with released = true the sides are held only in
// the static problem and absorbing in the run.
Loads block_loads(const FeModel& m, bool sides_held) {
  const auto& ns = m.mesh().node_sets;
  Loads l;
  l.gravity = Vec2(0, -kG);
  l.dirichlet.push_back({ns.at("bottom"), 0, false, TimeFunction::constant(0.0)});
  l.dirichlet.push_back({ns.at("bottom"), 1, false, TimeFunction::constant(0.0)});
  if (sides_held) {
    l.dirichlet.push_back({ns.at("left"), 0, false, TimeFunction::constant(0.0)});
    l.dirichlet.push_back({ns.at("right"), 0, false, TimeFunction::constant(0.0)});
  } else {
    l.absorbing.push_back(m.mesh().edge_sets.at("left"));
    l.absorbing.push_back(m.mesh().edge_sets.at("right"));
  }
  return l;
}

void expect_k0_state(const FeModel& m, const std::vector<MaterialState>& states) {
  const double k0 = kNu / (1 - kNu), tol = 1e-6 * kRho * kG * kH;
  for (int e = 0; e < m.n_elements(); ++e) {
    Vec4 s = Vec4::Zero();
    double y = 0;
    for (int g = 0; g < m.ngp(e); ++g) {
      s += states[m.first_point(e) + g].stress / m.ngp(e);
      y += m.point(e, g).y() / m.ngp(e);
    }
    const double sv = -kRho * kG * (kH - y);
    EXPECT_NEAR(s[1], sv, tol) << "element " << e;
    EXPECT_NEAR(s[0], k0 * sv, tol) << "element " << e;
    EXPECT_NEAR(s[2], 0.0, tol) << "element " << e;
  }
}

// Largest kinetic energy over n explicit steps started from g (or stress-free).
double largest_kinetic(const FeModel& m, const Loads& run, const GeostaticState* g, int n) {
  ExplicitSolver fe(m, run, {});
  if (g) start_from_geostatic(*g, fe);
  double ke = 0;
  for (int i = 0; i < n; ++i) {
    fe.step();
    ke = std::max(ke, fe.energies().kinetic);
  }
  return ke;
}

double strain_energy(const GeostaticState& g, const AssembledLoads& l, int n_dofs) {
  std::vector<double> f(n_dofs, 0.0);
  l.external_force(1.0, f);
  double w = 0;
  for (int d = 0; d < n_dofs; ++d) w += 0.5 * f[d] * g.u[d];
  return w;
}
}  // namespace

TEST(Geostatic, LevelBlockHasTheK0State) {
  auto m = block(std::make_shared<LinearElastic>(kE, kNu, kRho));
  const Loads l = block_loads(*m, true);
  const GeostaticState g = solve_geostatic(*m, l);
  expect_k0_state(*m, g.states);
  // The explicit solver starts from the same stresses (fast kernel: f = K u).
  ExplicitSolver fe(*m, l, {});
  start_from_geostatic(g, fe);
  fe.step();
  expect_k0_state(*m, std::vector<MaterialState>(fe.states().begin(), fe.states().end()));
}

TEST(Geostatic, ExplicitRunStartsAtRestAlsoWithReleasedSides) {
  auto m = block(std::make_shared<LinearElastic>(kE, kNu, kRho));
  const Loads held = block_loads(*m, true);
  const GeostaticState g = solve_geostatic(*m, held);
  const AssembledLoads held_a(*m, held);
  const double w = strain_energy(g, held_a, m->n_dofs());
  ASSERT_GT(w, 0);
  EXPECT_LT(largest_kinetic(*m, held, &g, 2000), 1e-12 * w);
  Loads released = block_loads(*m, false);
  released.nodal_forces.push_back(released_reactions(g, held_a, AssembledLoads(*m, released)));
  EXPECT_EQ(released.nodal_forces[0].dofs.size(), 2u * (m->mesh().node_sets.at("left").size() - 1));
  EXPECT_LT(largest_kinetic(*m, released, &g, 2000), 1e-12 * w);
  // Sanity: from the stress-free state the block drops (kinetic energy of order w).
  EXPECT_GT(largest_kinetic(*m, held, nullptr, 2000), 0.1 * w);
}

TEST(Geostatic, MohrCoulombBlockStartsFromItsStates) {
  MohrCoulombParams p;
  p.E = kE;
  p.nu = kNu;
  p.rho = kRho;
  p.cohesion = 1e5;
  p.friction_deg = 30;
  p.dilatancy_deg = 0;
  auto m = block(std::make_shared<MohrCoulomb>(p));
  const Loads l = block_loads(*m, true);
  const GeostaticState g = solve_geostatic(*m, l, 4);
  expect_k0_state(*m, g.states);  // elastic: far from yield
  const double w = strain_energy(g, AssembledLoads(*m, l), m->n_dofs());
  EXPECT_LT(largest_kinetic(*m, l, &g, 500), 1e-12 * w);
}
