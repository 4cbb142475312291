#include "coupling/fe2/rve_tangent.hpp"

#include <cmath>

namespace fdem::fe2 {

Mat3 voigt_of_tensor(const double C[2][2][2][2]) {
  auto sym = [&](int i, int j, int k, int l) {
    return 0.25 * (C[i][j][k][l] + C[j][i][k][l] + C[i][j][l][k] + C[j][i][l][k]);
  };
  const int I[3][2] = {{0, 0}, {1, 1}, {0, 1}};
  Mat3 D;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) D(a, b) = sym(I[a][0], I[a][1], I[b][0], I[b][1]);
  return D;
}

Mat3 network_tangent(const dem::DemSystem& s) {
  const auto& p = s.particles;
  const auto& pl = s.pairs();
  const auto& law = s.law.p;
  double C[2][2][2][2] = {};
  const Mat2& h = s.cell.h;
  for (std::size_t i = 0; i + 1 < pl.start.size(); ++i)
    for (std::int32_t q = pl.start[i]; q < pl.start[i + 1]; ++q) {
      const auto j = pl.j[q];
      const Vec2 l(p.x[j] - p.x[i] + h(0, 0) * pl.sx[q] + h(0, 1) * pl.sy[q],
                   p.y[j] - p.y[i] + h(1, 0) * pl.sx[q] + h(1, 1) * pl.sy[q]);
      const double d = l.norm();
      const bool bonded = pl.state[q].bonded != 0;
      if (!bonded && d >= p.r[i] + p.r[j]) continue;  // open contact
      const Vec2 n = l / d, t(-n.y(), n.x());
      const Vec2 f(pl.fx[q], pl.fy[q]);
      const double fn = f.dot(n), ft = f.dot(t);
      // Sliding: an unbonded contact at its Coulomb limit has no tangential stiffness.
      const bool sliding = !bonded && std::abs(ft) >= law.mu * std::abs(fn) * (1 - 1e-9);
      const double kt = sliding ? 0.0 : law.kt;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 2; ++c)
            for (int e = 0; e < 2; ++e)
              C[a][b][c][e] += law.kn * n[a] * l[b] * n[c] * l[e] + kt * t[a] * l[b] * t[c] * l[e];
    }
  const double A = s.cell.area();
  for (auto& a : C)
    for (auto& b : a)
      for (auto& c : b)
        for (double& v : c) v /= A;
  return voigt_of_tensor(C);
}

Mat3 hex_lattice_tangent(double kn, double kt) {
  const double lam = std::sqrt(3.0) * (kn - kt) / 4, mu = std::sqrt(3.0) * (kn + kt) / 4;
  Mat3 D;
  D << lam + 2 * mu, lam, 0, lam, lam + 2 * mu, 0, 0, 0, mu;
  return D;
}

}  // namespace fdem::fe2
