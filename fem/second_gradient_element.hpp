#pragma once
// The mixed second-gradient element (docs/theory.md §3 "Second-gradient regularization";
// Matsushima, Chambon & Caillerie 2002, IJNME 54:499): Q8 displacements u, a relaxed displacement
// gradient psi_ij interpolated bilinearly on the four corner nodes (Q4), and one constant Lagrange
// multiplier lambda_ij per element tying psi to grad u (eq. 3.22). The element
// integrals are those of eq. 3.25, on the Gauss points of the model's rule; psi's
// shape functions use the Jacobian of the element's own (Q8) geometric map, so a curved
// Q8 keeps its geometry.
#include <Eigen/Core>

#include "fem/model.hpp"

namespace fdem::fem {

// Component index of a 2D second-order tensor: c = 2 i + j for T_ij.
struct SecondGradientElement {
  // C(c, 2a + i') = int dN_a/dx_j dA if i' = i (c = 2i + j): grad u averaged (eq. 3.25).
  Eigen::Matrix<double, 4, 16> C;
  // Q(c, 4I + c) = int N_I dA: psi averaged.
  Eigen::Matrix<double, 4, 16> Q;
  // P(4I + c, 4J + c) = int grad N_I . grad N_J dA: the second-gradient stiffness / D.
  Eigen::Matrix<double, 16, 16> P;
};

// Q4 shape functions of psi (N[4]) and their physical gradients (dNdx[8], 2I + k) at Gauss
// point g of Q8 element e.
void relaxed_shape(const FeModel& m, int e, int g, double* N, double* dNdx);

// The integrals of Q8 element e (InputError if e is not a Q8).
SecondGradientElement second_gradient_element(const FeModel& m, int e);

}  // namespace fdem::fem
