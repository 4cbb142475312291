#include "coupling/fe2/fe2_checkpoint.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/h5_file.hpp"

namespace fdem::fe2 {
namespace {
constexpr int kPartCols = 13;
constexpr int kInfoCols = 15;
}  // namespace

void write_checkpoint(const std::string& path, const fem::NewtonSolver& solver,
                      const RveMaterial& material, const CheckpointCounters& counters) {
  // Written beside and renamed: a stopped run never leaves a half-written checkpoint.
  const std::string tmp = path + ".tmp";
  {
    core::H5File f(tmp, core::H5File::Mode::Create);
    const auto states = solver.states();
    const std::uint64_t np = states.size();
    f.attribute("/checkpoint", "t", solver.time());
    f.attribute("/checkpoint", "next_dt", solver.next_dt());
    f.attribute("/checkpoint", "step", static_cast<std::int64_t>(counters.step));
    const std::vector<double> settles{static_cast<double>(counters.settle_events)};
    f.write("/checkpoint/settle_events", settles, {1});
    f.attribute("/checkpoint", "n_points", static_cast<std::int64_t>(np));
    const auto u = solver.displacement();
    f.write("/checkpoint/u", u, {u.size()});
    const auto fi = solver.internal_force();
    f.write("/checkpoint/f_int", fi, {fi.size()});
    const auto du = solver.previous_increment();  // the extrapolating predictor's input
    f.write("/checkpoint/du_prev", du, {du.size()});
    f.attribute("/checkpoint", "dt_prev", solver.previous_dt());
    const std::vector<double> control{solver.next_dq(), solver.previous_dq()};  // displacement control
    f.write("/checkpoint/control", control, {control.size()});
    std::vector<double> sig, eps, pl, eqp;
    std::vector<std::int64_t> slot, regime;
    for (const auto& s : states) {
      for (int c = 0; c < 4; ++c) { sig.push_back(s.stress[c]); eps.push_back(s.strain[c]); pl.push_back(s.plastic_strain[c]); }
      eqp.push_back(s.eq_plastic_strain);
      slot.push_back(s.slot);
      regime.push_back(s.regime);
    }
    f.write("/checkpoint/states/stress", sig, {np, 4});
    f.write("/checkpoint/states/strain", eps, {np, 4});
    f.write("/checkpoint/states/plastic_strain", pl, {np, 4});
    f.write("/checkpoint/states/eq_plastic_strain", eqp, {np});
    f.write("/checkpoint/states/slot", slot, {np});
    f.write("/checkpoint/states/regime", regime, {np});
    std::vector<std::int64_t> poff{0}, hoff{0}, pid, hids, broken;
    std::vector<double> pdata, hut, hth, cell, info;
    std::vector<std::uint8_t> hb, hc;
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(np); ++k) {
      const bool own = material.has(k);
      if (own) {
        const RveSnapshot s = material.converged_snapshot(k);
        const auto& p = s.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
          pid.push_back(p.id[i]);
          const double row[kPartCols] = {p.x[i], p.y[i], p.vx[i], p.vy[i], p.theta[i], p.omega[i], p.r[i],
                                         p.m[i], p.inv_m[i], p.inv_I[i], p.fx[i], p.fy[i], p.t[i]};
          pdata.insert(pdata.end(), row, row + kPartCols);
        }
        for (const auto& h : s.history) {
          hids.push_back(h.id_i);
          hids.push_back(h.id_j);
          hut.push_back(h.state.ut);
          hth.push_back(h.state.theta_r);
          hb.push_back(h.state.bonded);
          hc.push_back(h.state.cohesive);
        }
        cell.insert(cell.end(), {s.h(0, 0), s.h(0, 1), s.h(1, 0), s.h(1, 1)});
        broken.push_back(s.broken_bonds);
        const RvePointInfo& in = material.converged_info(k);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) info.push_back(in.tangent(a, b));
        info.insert(info.end(), {in.coordination, in.broken_fraction, in.unbalanced, in.inertia,
                                 static_cast<double>(in.steps), in.ok ? (in.loose ? 2.0 : 1.0) : 0.0});
      } else {
        cell.insert(cell.end(), 4, 0.0);
        broken.push_back(0);
        info.insert(info.end(), kInfoCols, 0.0);
      }
      poff.push_back(static_cast<std::int64_t>(pid.size()));
      hoff.push_back(static_cast<std::int64_t>(hut.size()));
    }
    f.write("/checkpoint/rve/particle_offset", poff, {np + 1});
    f.write("/checkpoint/rve/particle_id", pid, {pid.size()});
    f.write("/checkpoint/rve/particle_data", pdata, {pid.size(), kPartCols});
    f.write("/checkpoint/rve/history_offset", hoff, {np + 1});
    f.write("/checkpoint/rve/history_ids", hids, {hut.size(), 2});
    f.write("/checkpoint/rve/history_ut", hut, {hut.size()});
    f.write("/checkpoint/rve/history_theta_r", hth, {hut.size()});
    f.write("/checkpoint/rve/history_bonded", hb, {hut.size()});
    f.write("/checkpoint/rve/history_cohesive", hc, {hut.size()});
    f.write("/checkpoint/rve/cell", cell, {np, 4});
    f.write("/checkpoint/rve/broken_bonds", broken, {np});
    f.write("/checkpoint/rve/info", info, {np, kInfoCols});
    f.close();
  }
  std::filesystem::rename(tmp, path);
}

CheckpointCounters read_checkpoint(const std::string& path, fem::NewtonSolver& solver, RveMaterial& material,
                                   const std::string& where) {
  if (!std::filesystem::exists(path)) throw InputError(where + ": checkpoint file '" + path + "' does not exist");
  std::unique_ptr<core::H5File> fp;
  try {
    fp = std::make_unique<core::H5File>(path, core::H5File::Mode::Read);
  } catch (const std::exception& e) {
    throw InputError(where + ": '" + path + "' is not an HDF5 file: " + e.what());
  }
  core::H5File& f = *fp;
  if (!f.exists("/checkpoint/u")) throw InputError(where + ": '" + path + "' is not an FE2 checkpoint (no /checkpoint/u)");
  const auto np = static_cast<std::size_t>(f.read_double_attribute("/checkpoint", "n_points"));
  if (np != solver.states().size())
    throw InputError(where + ": checkpoint '" + path + "' has " + std::to_string(np) +
                     " Gauss points, the case has " + std::to_string(solver.states().size()));
  const double t = f.read_double_attribute("/checkpoint", "t");
  const double next_dt = f.read_double_attribute("/checkpoint", "next_dt");
  CheckpointCounters counters;
  counters.step = static_cast<long long>(f.read_double_attribute("/checkpoint", "step"));
  if (f.exists("/checkpoint/settle_events"))
    counters.settle_events = static_cast<int>(f.read_doubles("/checkpoint/settle_events").at(0));
  const auto u = f.read_doubles("/checkpoint/u");
  const auto fi = f.read_doubles("/checkpoint/f_int");
  const auto sig = f.read_doubles("/checkpoint/states/stress");
  const auto eps = f.read_doubles("/checkpoint/states/strain");
  const auto pl = f.read_doubles("/checkpoint/states/plastic_strain");
  const auto eqp = f.read_doubles("/checkpoint/states/eq_plastic_strain");
  const auto slot = f.read_ints("/checkpoint/states/slot");
  const auto regime = f.read_ints("/checkpoint/states/regime");
  std::vector<fem::MaterialState> states(np);
  for (std::size_t k = 0; k < np; ++k) {
    for (int c = 0; c < 4; ++c) {
      states[k].stress[c] = sig[4 * k + c];
      states[k].strain[c] = eps[4 * k + c];
      states[k].plastic_strain[c] = pl[4 * k + c];
    }
    states[k].eq_plastic_strain = eqp[k];
    states[k].slot = slot[k];
    states[k].regime = static_cast<int>(regime[k]);
  }
  // Checkpoints written before the extrapolating predictor existed have no du_prev.
  std::vector<double> du_prev;
  double dt_prev = 0;
  if (f.exists("/checkpoint/du_prev")) {
    du_prev = f.read_doubles("/checkpoint/du_prev");
    dt_prev = f.read_double_attribute("/checkpoint", "dt_prev");
  }
  solver.restore(t, next_dt, u, fi, states, du_prev, dt_prev);
  if (f.exists("/checkpoint/control")) {  // absent in checkpoints older than displacement control
    const auto control = f.read_doubles("/checkpoint/control");
    if (control.size() == 2) solver.restore_control(control[0], control[1]);
  }
  const auto poff = f.read_ints("/checkpoint/rve/particle_offset");
  const auto pid = f.read_ints("/checkpoint/rve/particle_id");
  const auto pdata = f.read_doubles("/checkpoint/rve/particle_data");
  const auto hoff = f.read_ints("/checkpoint/rve/history_offset");
  const auto hids = f.read_ints("/checkpoint/rve/history_ids");
  const auto hut = f.read_doubles("/checkpoint/rve/history_ut");
  const auto hth = f.read_doubles("/checkpoint/rve/history_theta_r");
  const auto hb = f.read_ints("/checkpoint/rve/history_bonded");
  // (checkpoints written before the flag existed: no pair marked cohesive)
  const auto hc = f.exists("/checkpoint/rve/history_cohesive") ? f.read_ints("/checkpoint/rve/history_cohesive")
                                                               : std::vector<std::int64_t>(hut.size(), 0);
  if (hc.size() != hut.size())
    throw InputError(where + ": checkpoint '" + path + "': /checkpoint/rve/history_cohesive has " +
                     std::to_string(hc.size()) + " entries, history_ut " + std::to_string(hut.size()));
  const auto cell = f.read_doubles("/checkpoint/rve/cell");
  const auto broken = f.read_ints("/checkpoint/rve/broken_bonds");
  const auto info = f.read_doubles("/checkpoint/rve/info");
  for (std::size_t k = 0; k < np; ++k) {
    if (!material.has(static_cast<std::int64_t>(k))) continue;
    if (poff[k + 1] == poff[k])
      throw InputError(where + ": checkpoint '" + path + "' has no RVE for Gauss point " + std::to_string(k));
    RveSnapshot s;
    auto& p = s.particles;
    for (auto i = poff[k]; i < poff[k + 1]; ++i) {
      const double* row = &pdata[static_cast<std::size_t>(i) * kPartCols];
      p.id.push_back(pid[i]);
      p.x.push_back(row[0]); p.y.push_back(row[1]); p.vx.push_back(row[2]); p.vy.push_back(row[3]);
      p.theta.push_back(row[4]); p.omega.push_back(row[5]); p.r.push_back(row[6]); p.m.push_back(row[7]);
      p.inv_m.push_back(row[8]); p.inv_I.push_back(row[9]);
      p.fx.push_back(row[10]); p.fy.push_back(row[11]); p.t.push_back(row[12]);
    }
    for (auto h = hoff[k]; h < hoff[k + 1]; ++h) {
      dem::ContactState st;
      st.ut = hut[h];
      st.theta_r = hth[h];
      st.bonded = static_cast<std::uint8_t>(hb[h]);
      st.cohesive = static_cast<std::uint8_t>(hc[h]);
      s.history.push_back({hids[2 * h], hids[2 * h + 1], st});
    }
    s.h << cell[4 * k], cell[4 * k + 1], cell[4 * k + 2], cell[4 * k + 3];
    s.broken_bonds = broken[k];
    RvePointInfo in;
    const double* row = &info[k * kInfoCols];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) in.tangent(a, b) = row[3 * a + b];
    in.coordination = row[9]; in.broken_fraction = row[10]; in.unbalanced = row[11]; in.inertia = row[12];
    in.steps = static_cast<std::int64_t>(row[13]); in.ok = row[14] != 0; in.loose = row[14] == 2;
    material.restore(static_cast<std::int64_t>(k), s, in);
  }
  return counters;
}

}  // namespace fdem::fe2
