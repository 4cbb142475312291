#include "coupling/fe2/fe2_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "coupling/fe2/rve_preparation.hpp"

namespace fdem::fe2 {

void write_rve_snapshot(core::H5File& f, const std::string& g, const dem::DemSystem& s,
                        const BondSet& initial_bonds, double time) {
  const auto& p = s.particles;
  const std::size_t n = p.size();
  std::vector<double> pos(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[2 * i] = p.x[i];
    pos[2 * i + 1] = p.y[i];
  }
  f.write(g + "/position", pos, {n, 2});
  f.write(g + "/radius", p.r, {n});
  const auto c = s.contacts();
  std::vector<std::int64_t> pairs;
  std::vector<double> fn, ft;
  std::vector<std::uint8_t> bonded;
  BondSet now;
  for (const auto& k : c) {
    pairs.push_back(k.i);
    pairs.push_back(k.j);
    fn.push_back(k.fn);
    ft.push_back(k.ft);
    bonded.push_back(k.bonded);
    if (k.bonded) now.insert(std::minmax(p.id[k.i], p.id[k.j]));
  }
  f.write(g + "/pairs", pairs, {c.size(), 2});
  f.write(g + "/fn", fn, {c.size()});
  f.write(g + "/ft", ft, {c.size()});
  f.write(g + "/bonded", bonded, {c.size()});
  // Broken bonds: bonded in the prepared RVE, not any more (as particle indices).
  std::vector<std::int64_t> idx_of_id;
  std::int64_t idmax = 0;
  for (auto id : p.id) idmax = std::max(idmax, id);
  idx_of_id.assign(idmax + 1, -1);
  for (std::size_t i = 0; i < n; ++i) idx_of_id[p.id[i]] = static_cast<std::int64_t>(i);
  std::vector<std::int64_t> broken;
  for (const auto& b : initial_bonds)
    if (!now.count(b) && b.first <= idmax && b.second <= idmax) {
      broken.push_back(idx_of_id[b.first]);
      broken.push_back(idx_of_id[b.second]);
    }
  f.write(g + "/broken_pairs", broken, {broken.size() / 2, 2});
  const std::vector<double> h{s.cell.h(0, 0), s.cell.h(0, 1), s.cell.h(1, 0), s.cell.h(1, 1)};
  f.write(g + "/cell", h, {2, 2});
  f.attribute(g, "time", time);
}

Fe2Output::Fe2Output(const std::string& dir, const fem::FeModel& model, const RveMaterial& material,
                     std::vector<RvePoint> rve_points, const std::string& case_path,
                     const std::string& case_text, int threads)
    : model_(&model),
      material_(&material),
      rve_points_(std::move(rve_points)),
      fe_(dir, model, case_path, case_text, threads),
      rve_((std::filesystem::path(dir) / "rve.h5").string(), core::H5File::Mode::Create),
      initial_bonds_(material.n_packings()) {
  // Each packing's bonds by particle ids (its images keep them): what is broken later.
  for (int p = 0; p < material.n_packings(); ++p)
    for (const auto& h : material.packing(p).history)
      if (h.state.bonded) initial_bonds_[p].insert(std::minmax(h.id_i, h.id_j));
  write_initial();
}

void Fe2Output::write_initial() {
  const RveMaterial& mat = *material_;
  // The mean initial tangent is the elastic moduli of the Lamé comparison of the hollow
  // cylinder.
  const Mat3 Dt = mat.mean_initial_tangent().transpose();  // row-major
  const std::vector<double> t(Dt.data(), Dt.data() + 9);
  const Mat2 s = mat.initial_stress();
  rve_.write("/initial/tangent", t, {3, 3});
  rve_.write("/initial/stress", std::vector<double>{s(0, 0), s(1, 1), s(0, 1)}, {3});
  rve_.attribute("/initial", "disks", static_cast<std::int64_t>(mat.initial().particles.size()));
  rve_.attribute("/initial", "mean_diameter", mean_diameter(mat.initial().particles));
  rve_.attribute("/initial", "dt", mat.options().model.dt);
  const auto np = static_cast<std::uint64_t>(model_->n_points());
  std::vector<double> ori, pk, ang;
  for (std::int64_t q = 0; q < model_->n_points(); ++q) {
    ori.push_back(mat.orientation(q));
    pk.push_back(mat.packing_of(q));
    ang.push_back(mat.rotation(q) * 180 / M_PI);
  }
  rve_.write("/initial/orientation", ori, {np});
  rve_.write("/initial/packing", pk, {np});
  rve_.write("/initial/angle", ang, {np});
}

void Fe2Output::write_internal(const std::string& g) {
  const RveMaterial& mat = *material_;
  std::vector<double> coord, broken, unbal, inertia, steps;
  for (std::int64_t q = 0; q < model_->n_points(); ++q) {
    const auto& in = mat.has(q) ? mat.converged_info(q) : RvePointInfo{};
    coord.push_back(in.coordination);
    broken.push_back(in.broken_fraction);
    unbal.push_back(in.unbalanced);
    inertia.push_back(in.inertia);
    steps.push_back(static_cast<double>(in.steps));
  }
  const std::uint64_t np = model_->n_points();
  rve_.write(g + "/coordination", coord, {np});
  rve_.write(g + "/broken_fraction", broken, {np});
  rve_.write(g + "/unbalanced", unbal, {np});
  rve_.write(g + "/inertia", inertia, {np});
  rve_.write(g + "/steps", steps, {np});
}

void Fe2Output::snapshot(const fem::NewtonSolver& solver) {
  if (solver.second_gradient())
    fe_.write_second_gradient(*solver.second_gradient(), solver.unknowns());
  fe_.write_fields(solver.time(), solver.displacement(), {}, solver.states());
  const int k = outputs_++;
  const std::string g = "/internal/" + std::to_string(k);
  write_internal(g);
  rve_.attribute(g, "time", solver.time());
  const RveMaterial& mat = *material_;
  for (const auto& rp : rve_points_) {
    const std::int64_t q = static_cast<std::int64_t>(model_->first_point(rp.element)) + rp.point;
    if (!mat.has(q)) continue;
    const std::string p = "/rve/" + std::to_string(q);
    write_rve_snapshot(rve_, p + "/" + std::to_string(k), mat.converged(q),
                       initial_bonds_[mat.packing_of(q)], solver.time());
    rve_.attribute(p, "element", static_cast<std::int64_t>(rp.element));
    rve_.attribute(p, "point", static_cast<std::int64_t>(rp.point));
  }
  rve_.flush();
}

// Means over the model (area-weighted Gauss points: the homogeneous element tests) and
// the extremes of the converged RVEs.
void Fe2Output::record_means(const fem::NewtonSolver& solver) {
  const fem::FeModel& m = *model_;
  const RveMaterial& mat = *material_;
  fem::Vec4 ms = fem::Vec4::Zero(), me = fem::Vec4::Zero();
  double area = 0, imax = 0, umax = 0;
  int loose = 0;  // points whose converged RVE was accepted by solve.accept_unbalanced
  for (int e = 0; e < m.n_elements(); ++e)
    for (int g = 0; g < m.ngp(e); ++g) {
      const auto q = static_cast<std::size_t>(m.first_point(e)) + g;
      const double w = m.wdet(e, g);
      ms += w * solver.states()[q].stress;
      me += w * solver.states()[q].strain;
      area += w;
      if (mat.has(q)) {
        imax = std::max(imax, mat.converged_info(q).inertia);
        umax = std::max(umax, mat.converged_info(q).unbalanced);
        loose += mat.converged_info(q).loose;
      }
    }
  ms /= area;
  me /= area;
  series("mean_sxx", ms[0]);
  series("mean_syy", ms[1]);
  series("mean_sxy", ms[2]);
  series("mean_exx", me[0]);
  series("mean_eyy", me[1]);
  series("mean_exy", me[2]);
  series("rve_max_inertia", imax);
  series("rve_max_unbalanced", umax);
  series("rve_loose_points", loose);
}

void Fe2Output::record(const fem::NewtonSolver& solver, const fem::NewtonStepReport& r,
                       int settle_events, double shortcut_error, bool controlled) {
  series("time", solver.time());
  series("settle_events", settle_events);
  // The Newton figures of every static run (as cases' write_step_report).
  series("iterations", r.iterations);
  series("cuts", r.cuts);
  series("residual", r.residual);
  series("stalled", r.stalled ? 1 : 0);
  record_means(solver);
  const RveMaterial& mat = *material_;
  series("rve_solves", static_cast<double>(mat.solves()));
  series("rve_dem_steps", static_cast<double>(mat.dem_steps()));
  series("rve_predictions", static_cast<double>(mat.predictions()));
  series("rve_shortcut_error", shortcut_error);
  if (controlled) series("control_value", solver.control_value());
}

void Fe2Output::close() {
  fe_.close();
  rve_.close();
}

}  // namespace fdem::fe2
