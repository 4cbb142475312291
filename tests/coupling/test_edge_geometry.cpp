// Closest points on straight and quadratic (Q8) edges, against brute-force sampling.
#include <gtest/gtest.h>

#include <random>

#include "coupling/edge_geometry.hpp"

namespace fdem::coupling {
namespace {

double brute_force_distance(const EdgeNodes& e, const Vec2& q) {
  double best = 1e300;
  for (int k = 0; k <= 200000; ++k) {
    const double xi = -1 + 2.0 * k / 200000;
    best = std::min(best, (edge_point(e, xi).x - q).norm());
  }
  return best;
}

TEST(EdgeGeometry, ClosestPointOnCurvedQuadraticEdgeMatchesBruteForce) {
  // A Q8 edge along an arc of radius 1 (mid-node on the arc): curvature as in the annulus.
  EdgeNodes e;
  e.quadratic = true;
  e.a = Vec2(1, 0);
  e.b = Vec2(std::cos(0.6), std::sin(0.6));
  e.m = Vec2(std::cos(0.3), std::sin(0.3));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 1.8);
  for (int k = 0; k < 200; ++k) {
    const Vec2 q(u(rng), u(rng));
    const EdgePoint p = closest_point(e, q);
    EXPECT_NEAR((p.x - q).norm(), brute_force_distance(e, q), 1e-9) << q.transpose();
    // The weights reproduce the point and sum to one (partition of unity).
    EXPECT_NEAR(p.N[0] + p.N[1] + p.N[2], 1.0, 1e-14);
  }
}

TEST(EdgeGeometry, StraightEdgeClosestPointAndOutwardNormal) {
  EdgeNodes e;
  e.a = Vec2(0, 0);
  e.b = Vec2(2, 0);  // element on the left (above): outward normal points down
  const EdgePoint p = closest_point(e, Vec2(0.5, -1));
  EXPECT_NEAR(p.x.x(), 0.5, 1e-15);
  EXPECT_NEAR(p.N[0], 0.75, 1e-15);
  EXPECT_EQ(p.end, -1);
  EXPECT_NEAR(outward_normal(p).y(), -1.0, 1e-15);
  EXPECT_EQ(closest_point(e, Vec2(-1, 1)).end, 0);
  EXPECT_EQ(closest_point(e, Vec2(3, 1)).end, 1);
}

}  // namespace
}  // namespace fdem::coupling
