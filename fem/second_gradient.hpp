#pragma once
// The second-gradient part of a model (docs/theory.md §3 "Second-gradient regularization"): the
// extra unknowns of the mixed element (psi on the corner nodes, lambda per element), their
// numbering after the 2 n_nodes displacement dofs, and the constant matrix K_sg of eq. 3.26 on all
// of them. Everything here is linear: the internal force of the enlarged system is the first-
// gradient material's (on u) plus K_sg x, and its tangent the material tangent plus K_sg.
//
// Scaling (eq. 3.27): the unknowns stored are psi~ = h psi and lambda~ = (h / E) lambda,
// h a mean element size and E a reference modulus of the materials, so that every unknown
// is a length and every residual row a force like those of u: the Newton tolerances then
// weigh them alike, and the LU factorization sees entries of one scale.
#include <Eigen/SparseCore>
#include <array>
#include <span>
#include <vector>

#include "fem/model.hpp"
#include "fem/second_gradient_law.hpp"

namespace fdem::fem {

class SecondGradient {
 public:
  // InputError if the model has another element than Q8 or the modulus is not > 0.
  SecondGradient(const FeModel& m, SecondGradientLaw law);

  const SecondGradientLaw& law() const { return law_; }
  int n_base() const { return n_base_; }  // 2 n_nodes
  int n_corners() const { return n_corners_; }
  int n_extra() const { return 4 * n_corners_ + 4 * n_elements_; }
  int n_total() const { return n_base_ + n_extra(); }
  // Dof of psi_c at corner node `node` (-1 if the node is a mid-side node), and of
  // lambda_c of element e; c = 2 i + j.
  int psi_dof(int node, int c) const;
  int lambda_dof(int e, int c) const { return n_base_ + 4 * n_corners_ + 4 * e + c; }
  double length_scale() const { return h_; }
  double modulus_scale() const { return E_; }
  // K_sg on all n_total dofs (eq. 3.26, scaled by eq. 3.27).
  const Eigen::SparseMatrix<double>& matrix() const { return K_; }
  // f += K_sg x (x and f of n_total entries).
  void add_force(std::span<const double> x, std::span<double> f) const;

  // Fields of a solution x (n_total entries), unscaled: psi_ij (c = 2i + j) and
  // grad psi (4i + 2j + k) at Gauss point g of element e; lambda_ij of element e.
  Eigen::Vector4d relaxed_gradient(std::span<const double> x, int e, int g) const;
  std::array<double, 8> relaxed_gradient_gradient(std::span<const double> x, int e, int g) const;
  Eigen::Vector4d multiplier(std::span<const double> x, int e) const;

 private:
  const FeModel* m_;
  SecondGradientLaw law_;
  int n_base_ = 0, n_corners_ = 0, n_elements_ = 0;
  std::vector<int> corner_index_;  // node -> corner index, -1 for a mid-side node
  double h_ = 1, E_ = 1;
  Eigen::SparseMatrix<double> K_;
};

}  // namespace fdem::fem
