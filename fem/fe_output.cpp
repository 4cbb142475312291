#include "fem/fe_output.hpp"

#include <cmath>
#include <filesystem>

#include "core/run_meta.hpp"

namespace fdem::fem {

double von_mises(const Vec4& s) {
  const double p = (s[0] + s[1] + s[3]) / 3;
  const double a = s[0] - p, b = s[1] - p, c = s[3] - p;
  return std::sqrt(1.5 * (a * a + b * b + c * c + 2 * s[2] * s[2]));
}

double strain_invariant(const Vec4& e) {
  const double v = (e[0] + e[1] + e[3]) / 3;
  const double a = e[0] - v, b = e[1] - v, c = e[3] - v;
  return std::sqrt(0.5 * (a * a + b * b + c * c + 2 * e[2] * e[2]));
}

std::vector<std::uint64_t> point_dims(const FeModel& model, int components) {
  std::vector<std::uint64_t> d;
  if (model.mixed()) {
    d.push_back(static_cast<std::uint64_t>(model.n_points()));
  } else {
    d.push_back(static_cast<std::uint64_t>(model.n_elements()));
    d.push_back(static_cast<std::uint64_t>(model.ngp()));
  }
  if (components > 0) d.push_back(static_cast<std::uint64_t>(components));
  return d;
}

core::XdmfGrid mesh_grid(const FeModel& model, const std::string& geometry_dataset) {
  const Mesh& m = model.mesh();
  core::XdmfGrid grid;
  grid.name = "mesh";
  grid.n_cells = static_cast<std::uint64_t>(m.n_elements());
  if (!model.mixed()) {
    grid.topology = xdmf_topology(m.type(0));
    grid.nodes_per_cell = model.npe();
    grid.topology_dataset = "/mesh/connectivity";
  } else {
    grid.topology = "Mixed";
    grid.topology_length = m.connectivity.size() + m.types.size();
    grid.topology_dataset = "/mesh/xdmf_topology";
  }
  grid.geometry_dataset = geometry_dataset;
  grid.n_points = static_cast<std::uint64_t>(m.n_nodes());
  return grid;
}

void write_mesh(core::H5File& h5, const FeModel& model) {
  const Mesh& m = model.mesh();
  std::vector<double> x(2 * m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    x[2 * n] = m.nodes[n][0];
    x[2 * n + 1] = m.nodes[n][1];
  }
  h5.write("/mesh/nodes", x, {m.nodes.size(), 2});
  std::vector<std::int64_t> c(m.connectivity.begin(), m.connectivity.end());
  const auto ne = static_cast<std::uint64_t>(m.n_elements());
  if (!model.mixed()) {
    h5.write("/mesh/connectivity", c, {ne, static_cast<std::uint64_t>(model.npe())});
  } else {
    h5.write("/mesh/connectivity", c, {c.size()});
    h5.write("/mesh/element_offsets", std::vector<std::int64_t>(m.offsets.begin(), m.offsets.end()),
             {m.offsets.size()});
    std::vector<std::int64_t> top;  // XDMF Mixed: type id, then the nodes, per cell
    top.reserve(c.size() + ne);
    for (int e = 0; e < m.n_elements(); ++e) {
      top.push_back(xdmf_mixed_id(m.type(e)));
      for (int v : m.element(e)) top.push_back(v);
    }
    h5.write("/mesh/xdmf_topology", top, {top.size()});
  }
  h5.attribute("/mesh", "element_type", m.type_names());
  std::vector<double> gp(static_cast<std::size_t>(model.n_points()) * 2);
  for (int e = 0; e < model.n_elements(); ++e)
    for (int g = 0; g < model.ngp(e); ++g) {
      const Vec2 p = model.point(e, g);
      gp[2 * (static_cast<std::size_t>(model.first_point(e)) + g)] = p[0];
      gp[2 * (static_cast<std::size_t>(model.first_point(e)) + g) + 1] = p[1];
    }
  h5.write("/mesh/gauss_points", gp, point_dims(model, 2));
  if (!model.mixed()) {
    h5.attribute("/mesh", "gauss_points", static_cast<std::int64_t>(model.ngp()));
  } else {
    std::vector<std::int64_t> off(model.n_elements() + 1);
    for (int e = 0; e <= model.n_elements(); ++e)
      off[e] = e < model.n_elements() ? model.first_point(e) : model.n_points();
    h5.write("/mesh/point_offsets", off, {off.size()});
  }
  for (const auto& [name, s] : m.node_sets) {
    std::vector<std::int64_t> v(s.begin(), s.end());
    h5.write("/mesh/node_sets/" + name, v, {v.size()});
  }
}

FeOutput::FeOutput(const std::string& dir, const FeModel& model, const std::string& case_path,
                   const std::string& case_text, int threads)
    : model_(&model),
      h5_((std::filesystem::create_directories(dir), dir + "/run.h5"), core::H5File::Mode::Create),
      xmf_(dir + "/run.xmf") {
  core::write_run_meta(h5_, "fem", case_path, case_text, threads);
  write_mesh(h5_, model);
  // On the disk before the first output: a disk that fills (or a kill) during it leaves a
  // file that opens, with the case and the mesh (docs/reliability.md "Faults injected").
  h5_.flush();
}

FeOutput::FeOutput(const std::string& dir, const FeModel& model, std::vector<core::XdmfStep> steps)
    : model_(&model),
      h5_(dir + "/run.h5", core::H5File::Mode::ReadWrite),
      xmf_(dir + "/run.xmf"),
      steps_(std::move(steps)) {}

void FeOutput::write_fields(double time, std::span<const double> u, std::span<const double> v,
                            std::span<const MaterialState> st) {
  const FeModel& m = *model_;
  const int k = static_cast<int>(steps_.size());
  const std::string g = "/fields/" + std::to_string(k);
  const auto nn = static_cast<std::uint64_t>(m.n_nodes());
  const auto ne = static_cast<std::uint64_t>(m.n_elements());
  const auto np = static_cast<std::uint64_t>(m.n_points());
  h5_.write(g + "/displacement", u, {nn, 2});
  if (!v.empty()) h5_.write(g + "/velocity", v, {nn, 2});
  std::vector<double> s(np * 4), e(np * 4), p(np);
  for (std::size_t i = 0; i < st.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      s[4 * i + c] = st[i].stress[c];
      e[4 * i + c] = st[i].strain[c];
    }
    p[i] = st[i].eq_plastic_strain;
  }
  h5_.write(g + "/stress", s, point_dims(m, 4));
  h5_.write(g + "/strain", e, point_dims(m, 4));
  h5_.write(g + "/plastic_strain", p, point_dims(m, 0));
  const char* names[7] = {"sxx",           "syy", "sxy", "szz", "von_mises", "strain_invariant",
                          "plastic_strain"};
  std::vector<std::vector<double>> cell(7, std::vector<double>(ne, 0.0));
  for (std::uint64_t el = 0; el < ne; ++el) {
    double w = 0;
    const int ng = m.ngp(static_cast<int>(el));
    for (int q = 0; q < ng; ++q) {
      const auto& x = st[static_cast<std::size_t>(m.first_point(static_cast<int>(el))) + q];
      const double wq = m.wdet(static_cast<int>(el), q);
      w += wq;
      for (int c = 0; c < 4; ++c) cell[c][el] += wq * x.stress[c];
      cell[4][el] += wq * von_mises(x.stress);
      cell[5][el] += wq * strain_invariant(x.strain);
      cell[6][el] += wq * x.eq_plastic_strain;
    }
    for (auto& c : cell) c[el] /= w;
  }
  core::XdmfGrid grid = mesh_grid(m, "/mesh/nodes");
  grid.attributes.push_back({"displacement", "Node", "Vector", g + "/displacement", {nn, 2}});
  if (!v.empty())
    grid.attributes.push_back({"velocity", "Node", "Vector", g + "/velocity", {nn, 2}});
  for (int c = 0; c < 7; ++c) {
    h5_.write(g + "/cell/" + names[c], cell[c], {ne});
    grid.attributes.push_back({names[c], "Cell", "Scalar", g + "/cell/" + names[c], {ne}});
  }
  for (auto& a : pending_) grid.attributes.push_back(std::move(a));
  pending_.clear();
  h5_.attribute(g, "time", time);
  steps_.push_back({time, {grid}});
  h5_.flush();
  core::write_xdmf(xmf_, "run.h5", steps_);
}

// Element averages of psi and of |Sigma| go to the cell data ParaView shows; the Gauss-point
// arrays keep the full fields (docs/theory.md eq. 3.23).
void FeOutput::write_second_gradient(const SecondGradient& sg, std::span<const double> x) {
  const FeModel& m = *model_;
  const std::string g = "/fields/" + std::to_string(steps_.size());
  const auto ne = static_cast<std::uint64_t>(m.n_elements());
  const auto np = static_cast<std::size_t>(m.n_points());
  std::vector<double> psi(np * 4), sig(np * 8), lam(ne * 4);
  std::vector<std::vector<double>> cell(5, std::vector<double>(ne, 0.0));
  for (int e = 0; e < m.n_elements(); ++e) {
    double w = 0;
    for (int q = 0; q < m.ngp(e); ++q) {
      const std::size_t k = static_cast<std::size_t>(m.first_point(e)) + q;
      const Eigen::Vector4d p = sg.relaxed_gradient(x, e, q);
      const auto s = double_stress(sg.law(), sg.relaxed_gradient_gradient(x, e, q));
      const double wq = m.wdet(e, q);
      double n2 = 0;
      for (int c = 0; c < 8; ++c) {
        sig[8 * k + c] = s[c];
        n2 += s[c] * s[c];
      }
      for (int c = 0; c < 4; ++c) {
        psi[4 * k + c] = p[c];
        cell[c][e] += wq * p[c];
      }
      cell[4][e] += wq * std::sqrt(n2);
      w += wq;
    }
    for (auto& c : cell) c[e] /= w;
    const Eigen::Vector4d l = sg.multiplier(x, e);
    for (int c = 0; c < 4; ++c) lam[4 * static_cast<std::size_t>(e) + c] = l[c];
  }
  h5_.write(g + "/relaxed_gradient", psi, point_dims(m, 4));
  h5_.write(g + "/double_stress", sig, point_dims(m, 8));
  h5_.write(g + "/multiplier", lam, {ne, 4});
  const char* names[5] = {"psi_xx", "psi_xy", "psi_yx", "psi_yy", "double_stress_norm"};
  for (int c = 0; c < 5; ++c) {
    h5_.write(g + "/cell/" + names[c], cell[c], {ne});
    pending_.push_back({names[c], "Cell", "Scalar", g + "/cell/" + names[c], {ne}});
  }
}

}  // namespace fdem::fem
