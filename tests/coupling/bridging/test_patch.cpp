// Patch test (docs/theory.md §5): an FE - lattice - FE strip under a uniform strain imposed on
// its far ends, started in the affine state. Ghost forces would move the disks and nodes in
// and near the two bridging zones away from their affine positions; the test measures how
// far, for an aligned lattice and one shifted by a quarter spacing.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/coupling/bridging/strip_problem.hpp"

namespace fdem::bridging::test {
namespace {

struct PatchResult {
  double deviation = 0;    // largest distance of a disk or node from its affine position (m)
  double ghost = 0;        // largest unbalanced force of the first step on a disk or node (N/m)
  double bond_force = 0;   // bond force of the affine state along x (N/m)
  double ghost_free = 0;   // ... on the disks outside the zone (not tied)
  double ghost_nodes = 0;  // ... on the FE nodes
};

PatchResult patch(ConstraintKind kind, double shift, int steps,
                  WeightProfile profile = WeightProfile::Cubic, double margin = 0) {
  StripSpec s;
  s.profile = profile;
  s.dem_margin = margin;
  s.constraint = kind;
  s.two_sided = true;
  s.shift = shift;
  s.fe_x0 = 0.0;
  s.fe_x1 = 0.4;
  s.fe2_x0 = 0.6;
  s.fe2_x1 = 1.0;
  s.dem_x0 = 0.3;
  s.dem_x1 = 0.7;
  const double eps = 1e-4;
  const double exx = eps, eyy = -eps / 3;  // plane strain, nu = 1/4: sigma_yy = 0
  const double xc = 0.5, yc = 0.5 * height(s);
  auto affine = [&](const Vec2& x) { return Vec2(exx * (x.x() - xc), eyy * (x.y() - yc)); };
  const fem::Mesh mesh = strip_mesh(s);
  fem::Loads loads;
  for (const char* set : {"left", "right"})
    for (int a : mesh.node_sets.at(set)) {
      const Vec2 u = affine(mesh.nodes[a]);
      for (int k = 0; k < 2; ++k)
        loads.dirichlet.push_back({{a}, k, false, fem::TimeFunction::constant(u[k])});
    }
  Strip st;
  std::vector<Vec2> x_ref;
  st.build(
      s, loads,
      [&](fem::ExplicitSolver& fe) {
        const auto& X = fe.model().mesh().nodes;
        std::vector<double> u(2 * X.size());
        for (std::size_t a = 0; a < X.size(); ++a) {
          const Vec2 v = affine(X[a]);
          u[2 * a] = v.x();
          u[2 * a + 1] = v.y();
        }
        fe.set_displacement(u);
      },
      [&](dem::DemSystem& d) {
        auto& P = d.particles;
        for (std::size_t i = 0; i < P.size(); ++i) {
          const Vec2 X(P.x[i], P.y[i]);
          x_ref.push_back(X);
          const Vec2 u = affine(X);
          P.x[i] += u.x();
          P.y[i] += u.y();
        }
      });
  st.start();
  PatchResult r;
  r.bond_force = s.kn * exx * 2 * s.r;
  const auto& P = st.dem.particles;
  const auto& X = st.model->mesh().nodes;
  for (int n = 0; n < steps; ++n) {
    st.coupling->step();
    if (n == 0) {  // first half-step velocities: dt/2 M^-1 (projected unbalanced force)
      const double h = 0.5 * st.coupling->dt();
      for (std::size_t i = 0; i < P.size(); ++i) {
        // P.v is v_1 = v_{1/2} + dt/2 F_1 / m: the tied half-step velocity is v_1 - dt/2 a_1.
        const double g = std::hypot(P.m[i] * P.vx[i] / h - P.fx[i], P.m[i] * P.vy[i] / h - P.fy[i]);
        r.ghost = std::max(r.ghost, g);
        if (!st.coupling->zone().contains(x_ref[i])) r.ghost_free = std::max(r.ghost_free, g);
      }
      const auto v = st.fe->velocity_half();
      const auto m = st.fe->nodal_mass();
      for (std::size_t d = 0; d < v.size(); ++d) {
        r.ghost = std::max(r.ghost, m[d] * std::abs(v[d]) / h);
        r.ghost_nodes = std::max(r.ghost_nodes, m[d] * std::abs(v[d]) / h);
      }
    }
    for (std::size_t i = 0; i < P.size(); ++i)
      r.deviation =
          std::max(r.deviation, (Vec2(P.x[i], P.y[i]) - x_ref[i] - affine(x_ref[i])).norm());
    const auto u = st.fe->displacement();
    for (std::size_t a = 0; a < X.size(); ++a)
      r.deviation = std::max(r.deviation, (Vec2(u[2 * a], u[2 * a + 1]) - affine(X[a])).norm());
  }
  return r;
}

// Where the ghost forces come from (docs/theory.md §5, "Patch test"). The disks just outside
// the zone are free, with weight 1 at their centre, but the contact points of their bonds
// into the zone lie inside it, weighted below 1: the affine lattice does not balance them,
// by (1 - alpha_c) times the bond force (aligned lattice, contact point d/4 inside a zone of
// 10 d: 1.84e-3 cubic, 2.5e-2 linear). BridgingZone::dem_margin = r moves alpha_DEM = 1 to r
// before the DEM side: then every contact of a free disk weighs 1 and its ghost force is
// round-off (to the lattice's geometric non-linearity, 2.9e-5 here). What remains acts on the tied
// disks and the nodes: the lattice's contact sum and the Gauss rule integrate the weighted stress
// differently.
TEST(BridgingPatch, GhostForcesByWhereTheyAct) {
  const double d = 0.01, r = 0.5 * d;
  for (const auto prof : {WeightProfile::Cubic, WeightProfile::Linear})
    for (const double margin : {0.0, r})
      for (const double shift : {0.0, 0.25 * d}) {
        const PatchResult p = patch(ConstraintKind::Particle, shift, 1, prof, margin);
        std::printf(
            "particle, %s, margin %.3f m, shift %.4f m: ghost %.3e of the bond force, on the free "
            "disks %.3e, on the FE nodes %.3e\n",
            prof == WeightProfile::Cubic ? "cubic" : "linear", margin, shift,
            p.ghost / p.bond_force, p.ghost_free / p.bond_force, p.ghost_nodes / p.bond_force);
        if (margin > 0) {
          // What is left on the free disks is the lattice's own geometric non-linearity: its
          // free top and bottom rows' 60-degree bonds are stretched by d eps^2 / 6 (eps = 1e-4),
          // 2 sin 60 eps / 6 = 2.9e-5 of the bond force, with or without a coupling.
          EXPECT_LT(p.ghost_free, 3e-5 * p.bond_force);
        } else if (shift == 0) {
          const double one_minus_alpha = prof == WeightProfile::Cubic ? 1.84e-3 : 2.5e-2;
          EXPECT_NEAR(p.ghost_free, one_minus_alpha * p.bond_force,
                      0.02 * one_minus_alpha * p.bond_force);
        }
      }
}

TEST(BridgingPatch, GhostForcesOfAnAlignedAndAShiftedLattice) {
  const double d = 0.01, eps_L = 1e-4 * 0.5;
  for (const auto kind : {ConstraintKind::Particle, ConstraintKind::Nodal})
    for (const double shift : {0.0, 0.25 * d}) {
      const PatchResult r = patch(kind, shift, 200);
      std::printf(
          "%s, shift %.4f m: first-step ghost force %.3e N/m (%.3e of the bond force), "
          "largest deviation %.3e m (%.3e of the end displacement)\n",
          kind == ConstraintKind::Particle ? "particle" : "nodal", shift, r.ghost,
          r.ghost / r.bond_force, r.deviation, r.deviation / eps_L);
      // Not round-off: the lattice's contact sum and the FE Gauss rule integrate the weighted
      // stress differently (docs/theory.md §5). Measured (cubic, 4 rows, h = 2d, zone 10d):
      // particle 3.8e-3 / 3.3e-3 of the bond force, deviation 2.4e-4 of the end displacement;
      // nodal 3.9e-3 / 7.5e-3, deviation 1.7e-3 / 3.2e-3 (aligned / shifted).
      const bool particle = kind == ConstraintKind::Particle;
      EXPECT_LT(r.ghost, (particle ? 5e-3 : 1e-2) * r.bond_force);
      EXPECT_LT(r.deviation, (particle ? 5e-4 : 5e-3) * eps_L);
    }
}

}  // namespace
}  // namespace fdem::bridging::test
