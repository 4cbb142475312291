#pragma once
// The continuum strip that carries the same long waves as a free strip of a bonded hexagonal
// lattice (docs/theory.md §5, "Continuum equivalent of a lattice strip"). A thin strip is
// softer than the bulk lattice of (5.2): the disks of its free sides miss bonds and relax
// non-affinely, so an FE strip of the bulk-equivalent material meets it with an impedance
// jump (4 rows: the lattice strip has 0.81 of the axial stiffness, R_E = 2.7e-3 at long
// waves). This helper gives the plane-strain E, nu, rho of an FE strip of a given height with
// the lattice strip's mass and axial stiffness per length and its lateral strain.
//
// The strip is the `hexagonal` particle source (cases/dem_sections.cpp): columns along y,
// sqrt(3) r apart, of `rows` and rows - 1 touching disks in turn; its axis is x, its sides
// are free. Central-force bonds only (kt = 0).
#include "dem/lattice_continuum.hpp"

namespace fdem::dem {

struct LatticeStrip {
  double axial_stiffness = 0;  // EA: axial force per unit axial strain (N per unit thickness)
  double mass_per_length = 0;  // kg/m per unit thickness
  double lateral_ratio = 0;    // -eps_yy / eps_xx of the relaxed strip (least squares over y)
};

// Long-wave (uniform axial strain, periodic along x) response of the strip; InputError unless
// kt = 0 and rows >= 2 (and what hexagonal_lattice_continuum checks).
LatticeStrip hexagonal_strip(const HexLattice& lattice, int rows);

// Plane-strain E, nu, rho of a continuum strip of height `height` with the same axial
// stiffness, mass per length and lateral strain as hexagonal_strip(lattice, rows):
//   E / (1 - nu^2) height = EA,  nu / (1 - nu) = lateral_ratio,  rho height = m'.
ContinuumEquivalent hexagonal_strip_continuum(const HexLattice& lattice, int rows, double height);

}  // namespace fdem::dem
