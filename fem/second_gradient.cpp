#include "fem/second_gradient.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "fem/second_gradient_element.hpp"

namespace fdem::fem {

SecondGradient::SecondGradient(const FeModel& m, SecondGradientLaw law)
    : m_(&m), law_(law), n_base_(m.n_dofs()), n_elements_(m.n_elements()) {
  if (!(law.modulus > 0) || !std::isfinite(law.modulus))
    throw InputError("second_gradient.modulus must be > 0 (got " + std::to_string(law.modulus) +
                     "); leave the key out for the local (first-gradient) model");
  corner_index_.assign(m.n_nodes(), -1);
  double area = 0;
  for (int e = 0; e < n_elements_; ++e) {
    if (m.type(e) != ElementType::Q8)
      throw InputError(m.mesh().source + ": the second-gradient model needs Q8 elements; element " +
                       std::to_string(e) + " is a " + element_name(m.type(e)));
    const auto c = m.mesh().element(e);
    for (int a = 0; a < 4; ++a)
      if (corner_index_[c[a]] < 0) corner_index_[c[a]] = n_corners_++;
    area += m.element_area(e);
  }
  h_ = std::sqrt(area / std::max(1, n_elements_));
  E_ = 0;
  for (const auto& mat : m.materials()) E_ = std::max(E_, mat->elastic_tangent()(0, 0));
  if (!(E_ > 0)) E_ = 1;
  // eq. 3.26 with the scaling of eq. 3.27, element by element in a fixed order.
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(n_elements_) * (2 * 64 + 2 * 64 + 256));
  const double ku = E_ / h_, kp = E_ / (h_ * h_), kd = law_.modulus / (h_ * h_);
  for (int e = 0; e < n_elements_; ++e) {
    const SecondGradientElement k = second_gradient_element(m, e);
    const auto c = m.mesh().element(e);
    int ud[16], pd[16];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 2; ++i) ud[2 * a + i] = 2 * c[a] + i;
    for (int I = 0; I < 4; ++I)
      for (int q = 0; q < 4; ++q) pd[4 * I + q] = psi_dof(c[I], q);
    for (int r = 0; r < 4; ++r) {
      const int l = lambda_dof(e, r);
      for (int j = 0; j < 16; ++j) {
        if (k.C(r, j) != 0) {
          t.emplace_back(l, ud[j], -ku * k.C(r, j));
          t.emplace_back(ud[j], l, -ku * k.C(r, j));
        }
        if (k.Q(r, j) != 0) {
          t.emplace_back(l, pd[j], kp * k.Q(r, j));
          t.emplace_back(pd[j], l, kp * k.Q(r, j));
        }
      }
    }
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        if (k.P(i, j) != 0) t.emplace_back(pd[i], pd[j], kd * k.P(i, j));
  }
  K_.resize(n_total(), n_total());
  K_.setFromTriplets(t.begin(), t.end());
  K_.makeCompressed();
}

int SecondGradient::psi_dof(int node, int c) const {
  const int k = corner_index_[node];
  return k < 0 ? -1 : n_base_ + 4 * k + c;
}

void SecondGradient::add_force(std::span<const double> x, std::span<double> f) const {
  // Column-major: f_r += K_rc x_c, column by column (a fixed order: thread-count independent).
  for (int col = 0; col < K_.outerSize(); ++col) {
    const double xc = x[col];
    if (xc == 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K_, col); it; ++it)
      f[it.row()] += it.value() * xc;
  }
}

Eigen::Vector4d SecondGradient::relaxed_gradient(std::span<const double> x, int e, int g) const {
  double N[4], dN[8];
  relaxed_shape(*m_, e, g, N, dN);
  const auto c = m_->mesh().element(e);
  Eigen::Vector4d p = Eigen::Vector4d::Zero();
  for (int I = 0; I < 4; ++I)
    for (int q = 0; q < 4; ++q) p[q] += N[I] * x[psi_dof(c[I], q)];
  return p / h_;
}

std::array<double, 8> SecondGradient::relaxed_gradient_gradient(std::span<const double> x, int e,
                                                                int g) const {
  double N[4], dN[8];
  relaxed_shape(*m_, e, g, N, dN);
  const auto c = m_->mesh().element(e);
  std::array<double, 8> gp{};
  for (int I = 0; I < 4; ++I)
    for (int q = 0; q < 4; ++q)
      for (int k = 0; k < 2; ++k) gp[2 * q + k] += dN[2 * I + k] * x[psi_dof(c[I], q)] / h_;
  return gp;
}

Eigen::Vector4d SecondGradient::multiplier(std::span<const double> x, int e) const {
  Eigen::Vector4d l;
  for (int q = 0; q < 4; ++q) l[q] = x[lambda_dof(e, q)] * E_ / h_;
  return l;
}

}  // namespace fdem::fem
