#include "fem/assembly.hpp"

#include <cmath>

namespace fdem::fem {

// Below these sizes the loops run serially: a parallel region costs more than it saves
// (and much more on an oversubscribed machine). Results do not depend on it.
constexpr int kParallelNodes = 2048;
constexpr int kParallelElements = 256;

Mat2 displacement_gradient(const FeModel& m, std::span<const double> u, int e, int g) {
  const auto c = m.mesh().element(e);
  const double* d = m.dNdx(e, g);
  const int npe = static_cast<int>(c.size());
  Mat2 H = Mat2::Zero();
  for (int a = 0; a < npe; ++a) {
    const double ux = u[2 * c[a]], uy = u[2 * c[a] + 1];
    H(0, 0) += ux * d[2 * a];
    H(0, 1) += ux * d[2 * a + 1];
    H(1, 0) += uy * d[2 * a];
    H(1, 1) += uy * d[2 * a + 1];
  }
  return H;
}

void gather(const FeModel& m, std::span<const double> elem, std::span<double> f) {
  const auto off = m.node_offsets();
  const auto ent = m.node_entries();
  const int nn = m.n_nodes();
#pragma omp parallel for schedule(static) if (nn > kParallelNodes)
  for (int n = 0; n < nn; ++n) {
    double fx = 0, fy = 0;
    for (int k = off[n]; k < off[n + 1]; ++k) {
      fx += elem[2 * static_cast<std::size_t>(ent[k])];
      fy += elem[2 * static_cast<std::size_t>(ent[k]) + 1];
    }
    f[2 * n] = fx;
    f[2 * n + 1] = fy;
  }
}

int internal_force(const FeModel& m, std::span<const double> du,
                   std::span<const MaterialState> conv, std::span<MaterialState> trial,
                   std::span<double> f_int, ElementBuffer& buf, std::span<Mat3> tangents) {
  buf.resize_for(m);
  const int ne = m.n_elements();
  const int* offsets = m.mesh().offsets.data();
  const bool want = !tangents.empty();
  int failed = 0;
  // Costly materials (FE² RVEs): first every Gauss point on its own, dynamic schedule
  // (one costly update per thread at a time, whatever the element count); the element
  // loop below then only reads the responses. Each point writes its own slot: the
  // results do not depend on the schedule or the number of threads.
  const bool expensive = !m.costly_materials().empty();
  // Spread over processes (point_exchange.hpp): the points of this one, then the others'.
  if (expensive) {
    const int np = m.n_points();
    buf.responses.resize(np);
    const PointExchange* px = nullptr;
    for (const CostlyMaterial* c : m.costly_materials())
      if (c->exchange()) px = c->exchange();
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < np; ++k) {
      if (px && !px->computes(k)) continue;
      const int e = m.point_element(k), g = k - m.first_point(e);
      buf.responses[k] =
          m.material(e).update(displacement_gradient(m, du, e, g), conv[k], trial[k], want);
    }
    if (px) px->exchange(buf.responses, trial, want);
  }
#pragma omp parallel for schedule(static) reduction(+ : failed) if (ne > kParallelElements)
  for (int e = 0; e < ne; ++e) {
    const int npe = offsets[e + 1] - offsets[e], ngp = m.ngp(e);
    double* fe = &buf.data[2 * static_cast<std::size_t>(offsets[e])];
    for (int i = 0; i < 2 * npe; ++i) fe[i] = 0;
    const Material& mat = m.material(e);
    for (int g = 0; g < ngp; ++g) {
      const std::size_t k = static_cast<std::size_t>(m.first_point(e)) + g;
      const MaterialResponse r =
          expensive ? buf.responses[k]
                    : mat.update(displacement_gradient(m, du, e, g), conv[k], trial[k], want);
      if (!r.ok || !std::isfinite(r.stress.sum())) ++failed;
      if (want) tangents[k] = r.tangent;
      // f_a = int B_a^T sigma dA: (dNa/dx sxx + dNa/dy sxy, dNa/dx sxy + dNa/dy syy)
      const double* d = m.dNdx(e, g);
      const double w = m.wdet(e, g);
      const double sxx = r.stress[0] * w, syy = r.stress[1] * w, sxy = r.stress[2] * w;
      for (int a = 0; a < npe; ++a) {
        fe[2 * a] += d[2 * a] * sxx + d[2 * a + 1] * sxy;
        fe[2 * a + 1] += d[2 * a] * sxy + d[2 * a + 1] * syy;
      }
    }
  }
  gather(m, buf.data, f_int);
  return failed;
}

void elastic_force(const FeModel& m, std::span<const double> v, std::span<double> f,
                   ElementBuffer& buf, std::span<const Mat3> tangents) {
  buf.resize_for(m);
  const int ne = m.n_elements();
  const int* offsets = m.mesh().offsets.data();
#pragma omp parallel for schedule(static) if (ne > kParallelElements)
  for (int e = 0; e < ne; ++e) {
    const int npe = offsets[e + 1] - offsets[e], ngp = m.ngp(e);
    double* fe = &buf.data[2 * static_cast<std::size_t>(offsets[e])];
    for (int i = 0; i < 2 * npe; ++i) fe[i] = 0;
    const Mat3 Cel = tangents.empty() ? m.material(e).elastic_tangent() : Mat3::Zero();
    for (int g = 0; g < ngp; ++g) {
      const Mat3& C =
          tangents.empty() ? Cel : tangents[static_cast<std::size_t>(m.first_point(e)) + g];
      const Mat2 H = displacement_gradient(m, v, e, g);
      const Vec3 s = C * Vec3(H(0, 0), H(1, 1), H(0, 1) + H(1, 0)) * m.wdet(e, g);
      const double* d = m.dNdx(e, g);
      for (int a = 0; a < npe; ++a) {
        fe[2 * a] += d[2 * a] * s[0] + d[2 * a + 1] * s[2];
        fe[2 * a + 1] += d[2 * a] * s[2] + d[2 * a + 1] * s[1];
      }
    }
  }
  gather(m, buf.data, f);
}

void element_stiffness(const FeModel& m, int e, const Mat3* C, double* ke) {
  const int npe = m.npe(e), nd = 2 * npe;
  for (int i = 0; i < nd * nd; ++i) ke[i] = 0;
  for (int g = 0; g < m.ngp(e); ++g) {
    const double* d = m.dNdx(e, g);
    const double w = m.wdet(e, g);
    // K_ab = B_a^T C B_b w, B_a = [dx 0; 0 dy; dy dx]
    for (int a = 0; a < npe; ++a) {
      const double ax = d[2 * a], ay = d[2 * a + 1];
      // rows of B_a^T C (2 x 3)
      double r0[3], r1[3];
      for (int j = 0; j < 3; ++j) {
        r0[j] = (ax * C[g](0, j) + ay * C[g](2, j)) * w;
        r1[j] = (ay * C[g](1, j) + ax * C[g](2, j)) * w;
      }
      for (int b = 0; b < npe; ++b) {
        const double bx = d[2 * b], by = d[2 * b + 1];
        ke[(2 * a) * nd + 2 * b] += r0[0] * bx + r0[2] * by;
        ke[(2 * a) * nd + 2 * b + 1] += r0[1] * by + r0[2] * bx;
        ke[(2 * a + 1) * nd + 2 * b] += r1[0] * bx + r1[2] * by;
        ke[(2 * a + 1) * nd + 2 * b + 1] += r1[1] * by + r1[2] * bx;
      }
    }
  }
}

TangentAssembler::TangentAssembler(const FeModel& m, std::span<const int> free_index) : m_(&m) {
  int nfree = 0;
  for (int f : free_index)
    if (f >= 0) nfree = std::max(nfree, f + 1);
  const int ne = m.n_elements();
  ke_offsets_.assign(ne + 1, 0);
  for (int e = 0; e < ne; ++e) {
    const std::size_t nd = 2 * static_cast<std::size_t>(m.npe(e));
    ke_offsets_[e + 1] = ke_offsets_[e] + nd * nd;
  }
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(ke_offsets_.back());
  for (int e = 0; e < ne; ++e) {
    const auto c = m.mesh().element(e);
    const int nd = 2 * m.npe(e);
    for (int i = 0; i < nd; ++i) {
      const int r = free_index[2 * c[i / 2] + i % 2];
      if (r < 0) continue;
      for (int j = 0; j < nd; ++j) {
        const int col = free_index[2 * c[j / 2] + j % 2];
        if (col >= 0) trip.emplace_back(r, col, 1.0);
      }
    }
  }
  K_.resize(nfree, nfree);
  K_.setFromTriplets(trip.begin(), trip.end());
  K_.makeCompressed();
  slot_.assign(ke_offsets_.back(), -1);
  for (int e = 0; e < ne; ++e) {
    const auto c = m.mesh().element(e);
    const int nd = 2 * m.npe(e);
    for (int i = 0; i < nd; ++i) {
      const int r = free_index[2 * c[i / 2] + i % 2];
      if (r < 0) continue;
      for (int j = 0; j < nd; ++j) {
        const int col = free_index[2 * c[j / 2] + j % 2];
        if (col < 0) continue;
        // column-major: find row r in column col
        const int* begin = K_.innerIndexPtr() + K_.outerIndexPtr()[col];
        const int* end = K_.innerIndexPtr() + K_.outerIndexPtr()[col + 1];
        const int* it = std::lower_bound(begin, end, r);
        slot_[ke_offsets_[e] + static_cast<std::size_t>(i) * nd + j] =
            static_cast<int>(it - K_.innerIndexPtr());
      }
    }
  }
  ke_.resize(slot_.size());
}

const Eigen::SparseMatrix<double>& TangentAssembler::assemble(std::span<const Mat3> tangents) {
  const FeModel& m = *m_;
  const int ne = m.n_elements();
#pragma omp parallel for schedule(static) if (ne > kParallelElements)
  for (int e = 0; e < ne; ++e)
    element_stiffness(m, e, &tangents[m.first_point(e)], &ke_[ke_offsets_[e]]);
  double* v = K_.valuePtr();
  std::fill(v, v + K_.nonZeros(), 0.0);
  const std::size_t total = slot_.size();
  for (std::size_t k = 0; k < total; ++k)
    if (slot_[k] >= 0) v[slot_[k]] += ke_[k];
  return K_;
}

}  // namespace fdem::fem
