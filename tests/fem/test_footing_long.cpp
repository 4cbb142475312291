// Long verification (ctest -L long): mesh refinement of the Prandtl footing. The limit
// load of the finer Q8 mesh is closer to (2 + pi) c than the default test's 30 x 25 mesh.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_solver.hpp"
#include "footing_problem.hpp"

using namespace fdem;
using namespace fdem::fem;

using fdem::fem::test_support::footing;

TEST(FootingLong, PrandtlLimitLoadImprovesWithMeshRefinement) {
  const double prandtl = 2 + kPi;
  const double q1 = footing(30, 25, 0.05, false).back().second;
  const double q2 = footing(60, 50, 0.05, false).back().second;
  std::printf("q/c: 30x25 %.4f, 60x50 %.4f, Prandtl %.4f\n", q1, q2, prandtl);
  EXPECT_LT(std::abs(q2 / prandtl - 1), std::abs(q1 / prandtl - 1));
  EXPECT_NEAR(q2 / prandtl, 1.0, 0.05);
}
