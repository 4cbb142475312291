#pragma once
// Quadrature rules on the reference square [-1,1]^2, the reference triangle
// {xi, eta >= 0, xi + eta <= 1} and the reference segment [-1,1]. A rule is data only;
// which rule an element uses is chosen by the discretization (Integration below).
#include <vector>

#include "core/types.hpp"

namespace fdem::fem {

struct QuadratureRule {
  std::vector<Vec2> points;     // reference coordinates
  std::vector<double> weights;  // sum = reference area (4 for the square, 1/2 triangle)
  int size() const { return static_cast<int>(points.size()); }
};

// Gauss-Legendre points on [-1,1], n = 1..3 (exact for polynomials of degree 2n-1).
void gauss_line(int n, std::vector<double>& x, std::vector<double>& w);
// Tensor-product n x n Gauss rule on the square.
QuadratureRule gauss_square(int n);
// Triangle rules: 1 point (degree 1) or 3 points (degree 2, Strang-Fix).
QuadratureRule gauss_triangle(int points);

}  // namespace fdem::fem
