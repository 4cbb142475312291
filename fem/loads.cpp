#include "fem/loads.hpp"

#include <algorithm>
#include <map>

#include "fem/absorbing_boundary.hpp"
#include "fem/quadrature.hpp"
#include "fem/reference_element.hpp"

namespace fdem::fem {

void add_edge_load(const Mesh& mesh, const EdgeLoad& load, double scale, std::vector<double>& f) {
  std::vector<double> s, w;
  gauss_line(3, s, w);
  for (const Edge& ed : load.edges) {
    const bool quad = ed[2] >= 0;
    const int nn = quad ? 3 : 2;
    Vec2 x[3];
    for (int a = 0; a < nn; ++a) x[a] = mesh.nodes[ed[a]];
    for (int q = 0; q < 3; ++q) {
      double N[3], dN[3];
      edge_shape(quad, s[q], N, dN);
      Vec2 p = Vec2::Zero(), tan = Vec2::Zero();
      for (int a = 0; a < nn; ++a) {
        p += N[a] * x[a];
        tan += dN[a] * x[a];
      }
      // Element on the left of a -> b: outward normal n ds = (t_y, -t_x) ds.
      const Vec2 nds(tan[1], -tan[0]);
      const double ds = nds.norm();
      const Vec2 n = nds / ds;
      Vec2 t;
      if (load.field)
        t = load.field(p, n);
      else if (load.kind == EdgeLoad::Kind::Pressure)
        t = -n;
      else
        t = load.traction;
      t *= scale * w[q] * ds;
      for (int a = 0; a < nn; ++a) {
        f[2 * ed[a]] += N[a] * t[0];
        f[2 * ed[a] + 1] += N[a] * t[1];
      }
    }
  }
}

void add_ground_motion(Loads& loads, std::vector<Edge> edges, TimeFunction vx, TimeFunction vy) {
  loads.absorbing.push_back(edges);
  loads.ground.push_back({std::move(edges), std::move(vx), std::move(vy)});
}

AssembledLoads::AssembledLoads(const FeModel& model, const Loads& loads) {
  n_dofs_ = model.n_dofs();
  const Mesh& mesh = model.mesh();
  auto sparse = [&](const std::vector<double>& dense, TimeFunction sc) {
    Part p;
    p.scale = std::move(sc);
    for (int i = 0; i < n_dofs_; ++i)
      if (dense[i] != 0) {
        p.dofs.push_back(i);
        p.values.push_back(dense[i]);
      }
    parts_.push_back(std::move(p));
  };
  for (const auto& el : loads.edge_loads) {
    std::vector<double> f(n_dofs_, 0.0);
    add_edge_load(mesh, el, 1.0, f);
    sparse(f, el.scale);
  }
  if (loads.gravity.squaredNorm() > 0) {
    // F_a = int rho N_a g dA
    std::vector<double> f(n_dofs_, 0.0);
    for (int e = 0; e < model.n_elements(); ++e) {
      const auto c = mesh.element(e);
      const double rho = model.material(e).density();
      for (int g = 0; g < model.ngp(e); ++g) {
        const double* N = model.N(e, g);
        for (int a = 0; a < model.npe(e); ++a)
          for (int k = 0; k < 2; ++k)
            f[2 * c[a] + k] += rho * N[a] * loads.gravity[k] * model.wdet(e, g);
      }
    }
    sparse(f, loads.gravity_scale);
  }
  for (const auto& nf : loads.nodal_forces) parts_.push_back({nf.scale, nf.dofs, nf.values});
  for (const auto& g : loads.ground) {
    // Input force C_a v_g (eq. 3.35): one part per component of v_g, column k of each C_a.
    const NodalDashpots d = lumped_dashpots(model, {g.edges});
    for (int k = 0; k < 2; ++k) {
      Part p;
      p.scale = k == 0 ? g.vx : g.vy;
      for (std::size_t i = 0; i < d.nodes.size(); ++i)
        for (int j = 0; j < 2; ++j) {
          p.dofs.push_back(2 * d.nodes[i] + j);
          p.values.push_back(d.c[i](j, k));
        }
      parts_.push_back(std::move(p));
    }
  }
  conds_ = loads.dirichlet;
  std::map<int, int> which;
  for (std::size_t c = 0; c < conds_.size(); ++c)
    for (int n : conds_[c].nodes) which[2 * n + conds_[c].component] = static_cast<int>(c);
  for (auto [dof, c] : which) {
    dofs_.push_back(dof);
    cond_of_.push_back(c);
  }
  free_index_.assign(n_dofs_, -1);
  std::size_t k = 0;
  for (int d = 0; d < n_dofs_; ++d) {
    if (k < dofs_.size() && dofs_[k] == d) {
      ++k;
      continue;
    }
    free_index_[d] = n_free_++;
  }
}

void AssembledLoads::external_force(double t, std::span<double> f) const {
  std::fill(f.begin(), f.end(), 0.0);
  add_external_force(t, f);
}

void AssembledLoads::add_external_force(double t, std::span<double> f) const {
  for (const auto& p : parts_) {
    const double s = p.scale.value(t);
    if (s == 0) continue;
    for (std::size_t i = 0; i < p.dofs.size(); ++i) f[p.dofs[i]] += s * p.values[i];
  }
}

double AssembledLoads::displacement(std::size_t i, double t) const {
  const auto& c = conds_[cond_of_[i]];
  return c.velocity ? c.f.integral(t) : c.f.value(t);
}

double AssembledLoads::velocity(std::size_t i, double t) const {
  const auto& c = conds_[cond_of_[i]];
  if (c.velocity) return c.f.value(t);
  const double h = 1e-7 * (1 + std::abs(t));
  return (c.f.value(t + h) - c.f.value(t - h)) / (2 * h);
}

}  // namespace fdem::fem
