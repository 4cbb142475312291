#pragma once
// Set-up shared by the bridging-zone tests: an FE strip (Q4, or another element type) and a
// bonded hexagonal DEM lattice that overlap in one or two bands along x. The FE material is
// the lattice's continuum equivalent (dem/lattice_continuum.hpp).
#include <cmath>
#include <memory>
#include <vector>

#include "coupling/bridging/bridging_coupling.hpp"
#include "dem/lattice_continuum.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"

namespace fdem::bridging::test {

struct StripSpec {
  double r = 0.005;  // disk radius: spacing d = 2r, row pitch d sqrt(3)/2
  int rows = 4;      // lattice rows: the strip is rows * d sqrt(3)/2 high
  double kn = 1e6, kt = 0, rho_s = 2500;
  double dem_x0 = 0.3, dem_x1 = 0.7;  // lattice extent (its disks' cells fill it)
  double shift = 0;                   // lattice shifted along x by this (m)
  double fe_x0 = 0, fe_x1 = 0.4;      // FE extent (first piece)
  bool two_sided = false;             // a second FE piece [fe2_x0, fe2_x1] and a second band
  double fe2_x0 = 0.6, fe2_x1 = 1.0;
  double h = 0.02;  // FE element size along x
  int ny = 2;       // FE elements across the strip
  fem::ElementType type = fem::ElementType::Q4;
  double zone_width = 0.1;  // each band: [dem_x0, dem_x0 + w] (and [dem_x1 - w, dem_x1])
  WeightProfile profile = WeightProfile::Cubic;
  double w_min = 0.05;
  double dem_margin = 0;  // BridgingZone::dem_margin
  ConstraintKind constraint = ConstraintKind::Particle;
};

inline double pitch(const StripSpec& s) { return 2 * s.r * std::sqrt(3.0) / 2; }
inline double height(const StripSpec& s) { return s.rows * pitch(s); }

// FE rectangle [x0, x1] x [0, H]; with two_sided, the elements between the pieces removed.
inline fem::Mesh strip_mesh(const StripSpec& s) {
  fem::RectangleSpec rs;
  rs.type = s.type;
  const double x1 = s.two_sided ? s.fe2_x1 : s.fe_x1;
  rs.origin = {s.fe_x0, 0};
  rs.lx = x1 - s.fe_x0;
  rs.ly = height(s);
  rs.nx = static_cast<int>(std::lround(rs.lx / s.h));
  rs.ny = s.ny;
  fem::Mesh m = fem::rectangle_mesh(rs);
  if (!s.two_sided) return m;
  fem::Mesh out;
  out.source = "strip";
  std::vector<int> id(m.n_nodes(), -1);
  for (int e = 0; e < m.n_elements(); ++e) {
    Vec2 c = Vec2::Zero();
    for (int a : m.element(e)) c += m.nodes[a];
    c /= m.npe(e);
    if (c.x() > s.fe_x1 && c.x() < s.fe2_x0) continue;
    std::vector<int> nodes;
    for (int a : m.element(e)) {
      if (id[a] < 0) {
        id[a] = out.n_nodes();
        out.nodes.push_back(m.nodes[a]);
      }
      nodes.push_back(id[a]);
    }
    out.add_element(m.type(e), nodes);
  }
  const double tol = 1e-9 * s.h;
  for (int a = 0; a < out.n_nodes(); ++a) {
    if (std::abs(out.nodes[a].x() - s.fe_x0) < tol) out.node_sets["left"].push_back(a);
    if (std::abs(out.nodes[a].x() - x1) < tol) out.node_sets["right"].push_back(a);
  }
  return out;
}

inline BridgingZone strip_zone(const StripSpec& s) {
  BridgingZone z;
  z.profile = s.profile;
  z.w_min = s.w_min;
  z.dem_margin = s.dem_margin;
  const double H = height(s);
  z.bands.push_back(box_band({s.dem_x0, 0}, {s.dem_x0 + s.zone_width, H}, BoxSide::Left));
  if (s.two_sided)
    z.bands.push_back(box_band({s.dem_x1 - s.zone_width, 0}, {s.dem_x1, H}, BoxSide::Right));
  return z;
}

// Rows at y = (j + 1/2) pitch; in row j the disks sit at x0 + (i + 1/4 + (j odd) / 2) d.
inline void hex_lattice(dem::Particles& P, const StripSpec& s) {
  const double d = 2 * s.r;
  const int n = static_cast<int>(std::lround((s.dem_x1 - s.dem_x0) / d));
  std::int64_t id = 0;
  for (int j = 0; j < s.rows; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 x(s.dem_x0 + s.shift + (i + 0.25 + 0.5 * (j % 2)) * d, (j + 0.5) * pitch(s));
      if (x.x() > s.dem_x1 - 0.05 * d || x.x() < s.dem_x0) continue;  // (shifted lattice)
      P.add(id++, x, s.r, dem::disk_mass(s.rho_s, s.r));
    }
}

struct Strip {
  StripSpec spec;
  std::unique_ptr<fem::FeModel> model;
  std::unique_ptr<fem::ExplicitSolver> fe;
  dem::DemSystem dem;
  std::unique_ptr<BridgingCoupling> coupling;
  dem::ContinuumEquivalent eq;

  // loads: FE boundary conditions; edit_fe / edit_dem run before the coupling is built.
  template <class EditFe, class EditDem>
  void build(const StripSpec& s, const fem::Loads& loads, EditFe edit_fe, EditDem edit_dem,
             BridgingOptions o = {}) {
    spec = s;
    eq = dem::hexagonal_lattice_continuum({s.kn, s.kt, s.r, s.rho_s});
    auto mat = std::make_shared<fem::LinearElastic>(eq.young, eq.poisson, eq.density,
                                                    fem::PlaneMode::Strain);
    model = std::make_unique<fem::FeModel>(strip_mesh(s), fem::Integration::Default,
                                           std::vector<std::shared_ptr<const fem::Material>>{mat});
    const BridgingZone zone = strip_zone(s);
    weight_fe_model(*model, zone);
    fe = std::make_unique<fem::ExplicitSolver>(*model, loads, fem::ExplicitOptions{});
    edit_fe(*fe);
    hex_lattice(dem.particles, s);
    dem::ContactParams law;
    law.kn = s.kn;
    law.kt = s.kt;
    law.bond_normal_strength = law.bond_shear_strength = 1e30;
    dem.law = dem::ContactLaw(law);
    dem.skin = 0.2 * s.r;
    dem.track_energy = false;
    edit_dem(dem);
    o.constraint = s.constraint;
    coupling = std::make_unique<BridgingCoupling>(dem, *fe, zone, o);
  }
  // Prepares, bonds every touching pair and evaluates the forces of the bonded start.
  void start() {
    coupling->prepare();
    dem.bond_contacts(1e-3);
    dem.refresh_forces();
  }
};

struct NoEdit {
  template <class T>
  void operator()(T&) const {}
};
inline constexpr NoEdit no_edit{};

}  // namespace fdem::bridging::test
