// The continuum strip equivalent to a free strip of a bonded hexagonal lattice
// (dem/lattice_strip.hpp; docs/theory.md §5, "Continuum equivalent of a lattice strip")
// against the strip itself, simulated in a periodic cell: the `hexagonal` source's columns
// (rows and rows - 1 disks in turn) repeated along x, the cell much taller than the strip so
// that its sides are free. The cell is stretched along x at an imposed velocity gradient,
// held and relaxed with local damping; the axial force (Love-Weber stress times the cell's
// height) over the strain must be the helper's EA, and the slope of the disks' lateral
// displacement its lateral ratio. Tolerance 1e-5: geometric non-linearity O(eps) = 1e-7 and
// the relaxation residual.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "dem/lattice_strip.hpp"

using namespace fdem;
using namespace fdem::dem;

namespace {

constexpr double kR = 0.005, kKn = 1e6, kRho = 2500;

struct Measured {
  double ea = 0, lateral = 0;
};

Measured stretch_strip(int rows) {
  const int pairs = 4;  // column pairs along the cell
  const double s3 = std::sqrt(3.0), lx = pairs * 2 * s3 * kR, ly = (2 * rows + 40) * kR;
  DemSystem s;
  s.boundary = Boundary::Periodic;
  ContactParams p;
  p.kn = kKn;
  p.kt = 0;
  p.bond_normal_strength = 1e12;
  p.bond_shear_strength = 1e12;
  s.law = ContactLaw(p);
  Mat2 h;
  h << lx, 0, 0, ly;
  s.cell.set_h(h);
  const double m = disk_mass(kRho, kR), y0 = 0.5 * ly - rows * kR;
  std::int64_t id = 0;
  for (int c = 0; c < 2 * pairs; ++c)
    for (int k = 0; k < (c % 2 == 0 ? rows : rows - 1); ++k)
      s.particles.add(id++, Vec2(kR + c * s3 * kR, y0 + kR * (1 + c % 2) + 2 * kR * k), kR, m);
  std::vector<double> y_start(s.particles.y.begin(), s.particles.y.end());
  s.dt = 0.1 * std::sqrt(m / kKn);
  s.skin = 0.1 * kR;
  s.prepare();
  EXPECT_GT(s.bond_contacts(1e-6), 0);
  const int n = 100;
  const double e = 1e-7;
  Mat2 L = Mat2::Zero();
  L(0, 0) = e / (n * s.dt);
  s.cell.control.imposed_L = L;
  s.run(n);
  s.cell.control.imposed_L = Mat2::Zero();
  s.local_damping = 0.7;
  s.run(4000);
  EXPECT_LT(s.unbalanced_force_ratio(), 1e-6);
  const double exx = s.cell.h(0, 0) / lx - 1;
  Measured out;
  out.ea = s.stress()(0, 0) * ly / exx;
  double sy = 0, su = 0, syy = 0, syu = 0;
  const double np = static_cast<double>(s.particles.size());
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double y = y_start[static_cast<std::size_t>(s.particles.id[i])];
    const double u = s.particles.y[i] - y;
    sy += y;
    su += u;
    syy += y * y;
    syu += y * u;
  }
  out.lateral = -(np * syu - sy * su) / (np * syy - sy * sy) / exx;
  return out;
}

}  // namespace

TEST(LatticeStrip, AxialStiffnessAndLateralStrainOfTheSimulatedStrip) {
  const HexLattice lat{kKn, 0, kR, kRho};
  for (int rows : {2, 4, 8}) {
    const LatticeStrip st = hexagonal_strip(lat, rows);
    const Measured m = stretch_strip(rows);
    std::printf("rows %d: EA %.6e (simulated %.6e), lateral ratio %.6f (simulated %.6f)\n", rows,
                st.axial_stiffness, m.ea, st.lateral_ratio, m.lateral);
    EXPECT_NEAR(m.ea, st.axial_stiffness, 1e-5 * st.axial_stiffness);
    EXPECT_NEAR(m.lateral, st.lateral_ratio, 1e-5);
  }
}

TEST(LatticeStrip, WideStripsTendToTheBulkLatticeAndThinOnesAreSofter) {
  const HexLattice lat{kKn, 0, kR, kRho};
  const ContinuumEquivalent bulk = hexagonal_lattice_continuum(lat);
  const double e2d = bulk.young / (1 - bulk.poisson * bulk.poisson);
  // Mass-equivalent height of `rows` rows: 2 rows - 1 radii (rows - 1/2 disks per column).
  const double h4 = 7 * kR;
  const ContinuumEquivalent c4 = hexagonal_strip_continuum(lat, 4, h4);
  EXPECT_NEAR(c4.density, bulk.density, 1e-12 * bulk.density);
  const double ratio4 = c4.young / (1 - c4.poisson * c4.poisson) / e2d;
  std::printf("4 rows: axial stiffness %.6f of the bulk's, nu %.6f\n", ratio4, c4.poisson);
  EXPECT_NEAR(ratio4, 0.810989, 1e-6);  // an independent dense relaxation of the cell
  EXPECT_NEAR(hexagonal_strip(lat, 4).lateral_ratio, 0.402198, 1e-6);
  double last = 0;
  for (int rows : {8, 32, 128}) {
    const ContinuumEquivalent c = hexagonal_strip_continuum(lat, rows, (2 * rows - 1) * kR);
    const double ratio = c.young / (1 - c.poisson * c.poisson) / e2d;
    EXPECT_GT(ratio, last);  // the softer surface layers matter less and less
    last = ratio;
  }
  EXPECT_NEAR(last, 1.0, 0.01);
  EXPECT_NEAR(hexagonal_strip_continuum(lat, 128, 255 * kR).poisson, 0.25, 0.005);
}

TEST(LatticeStrip, BadInputIsAnInputError) {
  EXPECT_THROW(hexagonal_strip({kKn, 0.1 * kKn, kR, kRho}, 4), InputError);
  EXPECT_THROW(hexagonal_strip({kKn, 0, kR, kRho}, 1), InputError);
  EXPECT_THROW(hexagonal_strip_continuum({kKn, 0, kR, kRho}, 4, 0), InputError);
  EXPECT_THROW(hexagonal_strip({0, 0, kR, kRho}, 4), InputError);
}
