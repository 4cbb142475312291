// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics for the Eigen
// kernels instantiated here (GCC bug 105593, as in fem/lumped_mass.cpp): reading the
// intrinsics header first, with that warning off, silences these false positives only.
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/types.hpp"
#include "dem/lattice_strip.hpp"

namespace fdem::dem {

namespace {

struct StripBond {
  int i = 0, j = 0;  // disk j is in the period `shift` cells to the right of disk i's
  int shift = 0;
  Vec2 n{0, 0};  // unit vector from i to j
};

// One period of the strip: columns 0 (rows disks) and 1 (rows - 1), 2 sqrt(3) r long, and
// every touching pair (vertical within a column, at +-30 degrees between columns).
void strip_cell(double r, int rows, std::vector<Vec2>& x, std::vector<StripBond>& bonds) {
  const double s3 = std::sqrt(3.0);
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < (c == 0 ? rows : rows - 1); ++k)
      x.emplace_back(r + c * s3 * r, r * (1 + c) + 2 * r * k);
  const double period = 2 * s3 * r;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int s = 0; s <= 1; ++s) {  // each pair once: j right of i, or above it in a column
        const Vec2 d = x[j] + Vec2(s * period, 0) - x[i];
        const bool right = d.x() > 1e-9 * r, above = std::abs(d.x()) <= 1e-9 * r && d.y() > 0;
        if ((right || above) && std::abs(d.norm() - 2 * r) < 1e-9 * r)
          bonds.push_back({i, j, s, d / d.norm()});
      }
}

}  // namespace

LatticeStrip hexagonal_strip(const HexLattice& lattice, int rows) {
  const ContinuumEquivalent bulk = hexagonal_lattice_continuum(lattice);  // validates
  (void)bulk;
  if (lattice.kt != 0)
    throw InputError("hexagonal lattice strip: kt = " + core::fmt(lattice.kt) +
                     ", must be 0 (central-force bonds)");
  if (rows < 2)
    throw InputError("hexagonal lattice strip: rows = " + std::to_string(rows) + ", must be >= 2");
  const double r = lattice.radius, k = lattice.kn, period = 2 * std::sqrt(3.0) * r;
  std::vector<Vec2> x;
  std::vector<StripBond> bonds;
  strip_cell(r, rows, x, bonds);
  // Bond b stretches by n.(u_j - u_i) + shift period n_x eps for an axial strain eps = 1:
  // minimize 1/2 k sum (g_b.u + c_b)^2 over the disk displacements u, disk 0 held (the
  // translations; a periodic strip has no rotation) (docs/theory.md (5.9)).
  const int n = static_cast<int>(x.size()), m = 2 * n - 2;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m);
  auto dof = [](int disk, int comp) { return 2 * disk + comp - 2; };  // -1, -2: disk 0
  for (const auto& b : bonds) {
    const double c = b.shift * period * b.n.x();
    const int d[4] = {dof(b.j, 0), dof(b.j, 1), dof(b.i, 0), dof(b.i, 1)};
    const double g[4] = {b.n.x(), b.n.y(), -b.n.x(), -b.n.y()};
    for (int p = 0; p < 4; ++p) {
      if (d[p] < 0) continue;
      f[d[p]] -= k * g[p] * c;
      for (int q = 0; q < 4; ++q)
        if (d[q] >= 0) K(d[p], d[q]) += k * g[p] * g[q];
    }
  }
  const Eigen::VectorXd u = K.ldlt().solve(f);
  double energy = 0;
  for (const auto& b : bonds) {
    auto disp = [&](int disk) {
      return disk == 0 ? Vec2(0, 0) : Vec2(u[dof(disk, 0)], u[dof(disk, 1)]);
    };
    const double stretch = b.n.dot(disp(b.j) - disp(b.i)) + b.shift * period * b.n.x();
    energy += 0.5 * k * stretch * stretch;
  }
  // Lateral strain: the least-squares slope of u_y against y.
  double sy = 0, su = 0, syy = 0, syu = 0;
  for (int i = 0; i < n; ++i) {
    const double uy = i == 0 ? 0.0 : u[dof(i, 1)];
    sy += x[i].y();
    su += uy;
    syy += x[i].y() * x[i].y();
    syu += x[i].y() * uy;
  }
  LatticeStrip out;
  out.axial_stiffness = 2 * energy / period;  // energy per period = 1/2 EA period eps^2
  out.mass_per_length = n * lattice.density * kPi * r * r / period;
  out.lateral_ratio = -(n * syu - sy * su) / (n * syy - sy * sy);
  return out;
}

ContinuumEquivalent hexagonal_strip_continuum(const HexLattice& lattice, int rows, double height) {
  if (!(height > 0) || !std::isfinite(height))
    throw InputError("hexagonal lattice strip: height = " + core::fmt(height) +
                     ", must be finite and > 0");
  const LatticeStrip s = hexagonal_strip(lattice, rows);
  ContinuumEquivalent out;
  out.poisson = s.lateral_ratio / (1 + s.lateral_ratio);
  out.young = s.axial_stiffness / height * (1 - out.poisson * out.poisson);
  out.density = s.mass_per_length / height;
  return out;
}

}  // namespace fdem::dem
