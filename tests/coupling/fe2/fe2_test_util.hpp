#pragma once
// Shared fixtures of the FE² tests: a small bonded hexagonal lattice RVE (closed-form
// moduli) and a small random frictional packing, both built in a fraction of a second.
#include <cmath>

#include "coupling/fe2/rve_preparation.hpp"
#include "coupling/fe2/rve_tangent.hpp"

namespace fe2test {
using namespace fdem;

inline fe2::RveModel lattice_model(double kn = 1e7, double kt = 3e6) {
  fe2::RveModel m;
  m.contact.kn = kn;
  m.contact.kt = kt;
  m.contact.mu = 0.5;
  m.contact.bond_normal_strength = 1e9;  // springs only: never breaks, never slides
  m.contact.bond_shear_strength = 1e9;
  m.dt = 0;  // half the stable step
  m.skin = 0.2e-3;
  m.local_damping = 0.5;
  return m;
}
inline fdem::dem::DemSystem lattice(const fe2::RveModel& m, int nx = 6, int ny = 6) {
  return fe2::hex_lattice_rve(nx, ny, 1e-3, 2650, m);
}

// Small random packing: 64 disks compacted to 100 kPa, kappa = 1000, mu = 0.5, no bonds.
inline fe2::RveModel packing_model() {
  fe2::RveModel m;
  m.contact.kn = 1e8;
  m.contact.kt = 5e7;
  m.contact.mu = 0.5;
  m.skin = 0.2e-3;
  m.local_damping = 0.5;
  return m;
}
inline fe2::RandomRveSpec packing_spec() {
  fe2::RandomRveSpec s;
  s.nx = s.ny = 8;
  s.sigma0 = 1e5;
  s.friction = 0.5;
  s.bonds = false;
  s.seed = 5;
  return s;
}
// That packing, prepared once per test program and relaxed to 1e-4.
inline const fe2::RveSnapshot& packing_snapshot() {
  static const fe2::RveSnapshot snap = [] {
    auto s = fe2::prepare_random_rve(packing_spec(), packing_model());
    return fe2::initial_snapshot(s, 1e-4, 200000);
  }();
  return snap;
}
}  // namespace fe2test
