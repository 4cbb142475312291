#include "fem/second_gradient_element.hpp"

#include "core/error.hpp"
#include "fem/reference_element.hpp"

namespace fdem::fem {

void relaxed_shape(const FeModel& m, int e, int g, double* N, double* dNdx) {
  const Vec2& xi = m.rule(e).points[g];
  double N8[8], dN8[16], dN4[8];
  reference_element(ElementType::Q8).shape(xi, N8, dN8);
  reference_element(ElementType::Q4).shape(xi, N, dN4);
  // Jacobian of the Q8 map (the element's geometry), J_ij = dx_i / dxi_j.
  const auto c = m.mesh().element(e);
  double j00 = 0, j01 = 0, j10 = 0, j11 = 0;
  for (int a = 0; a < 8; ++a) {
    const Vec2& x = m.mesh().nodes[c[a]];
    j00 += x[0] * dN8[2 * a];
    j01 += x[0] * dN8[2 * a + 1];
    j10 += x[1] * dN8[2 * a];
    j11 += x[1] * dN8[2 * a + 1];
  }
  const double inv = 1.0 / (j00 * j11 - j01 * j10);
  for (int a = 0; a < 4; ++a) {
    const double g0 = dN4[2 * a], g1 = dN4[2 * a + 1];
    dNdx[2 * a] = (g0 * j11 - g1 * j10) * inv;
    dNdx[2 * a + 1] = (-g0 * j01 + g1 * j00) * inv;
  }
}

SecondGradientElement second_gradient_element(const FeModel& m, int e) {
  if (m.type(e) != ElementType::Q8)
    throw InputError(m.mesh().source + ": the second-gradient element needs Q8 elements; element " +
                     std::to_string(e) + " is a " + element_name(m.type(e)));
  SecondGradientElement k;
  k.C.setZero();
  k.Q.setZero();
  k.P.setZero();
  double N[4], dN[8];
  for (int g = 0; g < m.ngp(e); ++g) {
    const double w = m.wdet(e, g);
    const double* d = m.dNdx(e, g);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) k.C(2 * i + j, 2 * a + i) += d[2 * a + j] * w;
    relaxed_shape(m, e, g, N, dN);
    for (int I = 0; I < 4; ++I) {
      for (int c = 0; c < 4; ++c) k.Q(c, 4 * I + c) += N[I] * w;
      for (int J = 0; J < 4; ++J) {
        const double p = (dN[2 * I] * dN[2 * J] + dN[2 * I + 1] * dN[2 * J + 1]) * w;
        for (int c = 0; c < 4; ++c) k.P(4 * I + c, 4 * J + c) += p;
      }
    }
  }
  return k;
}

}  // namespace fdem::fem
