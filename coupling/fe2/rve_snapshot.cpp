#include "coupling/fe2/rve_snapshot.hpp"

namespace fdem::fe2 {

void take_snapshot(const dem::DemSystem& s, std::int64_t broken_bonds, RveSnapshot& out) {
  const dem::Particles& p = s.particles;
  dem::Particles& q = out.particles;
  // Vector copy-assignment keeps the destination's capacity.
  q.x = p.x; q.y = p.y; q.vx = p.vx; q.vy = p.vy; q.theta = p.theta; q.omega = p.omega;
  q.r = p.r; q.m = p.m; q.inv_m = p.inv_m; q.inv_I = p.inv_I;
  q.fx = p.fx; q.fy = p.fy; q.t = p.t; q.id = p.id;
  out.h = s.cell.h;
  out.broken_bonds = broken_bonds;
  // Same records as dem::pair_history, written into the reused vector.
  out.history.clear();
  const auto& pl = s.pairs();
  for (std::size_t i = 0; i + 1 < pl.start.size(); ++i)
    for (std::int32_t k = pl.start[i]; k < pl.start[i + 1]; ++k) {
      const auto& st = pl.state[k];
      if (st.ut == 0.0 && st.theta_r == 0.0 && !st.bonded && !st.cohesive) continue;
      out.history.push_back({p.id[i], p.id[pl.j[k]], st});
    }
}

dem::DemSystem build_rve(const RveSnapshot& snap, const RveModel& model) {
  dem::DemSystem s;
  s.boundary = dem::Boundary::Periodic;
  s.particles = snap.particles;
  s.cell.set_h(snap.h);
  s.law = dem::ContactLaw(model.contact);
  s.dt = model.dt > 0 ? model.dt : 0.5 * s.stable_time_step();  // 0: half the stable step
  s.skin = model.skin;
  s.local_damping = model.local_damping;
  s.track_energy = false;  // the solve needs no energy integrals (Hill-Mandel test turns it on)
  s.reorder = false;       // keep the snapshot's order: the saved forces stay with their disks
  s.prepare();
  dem::restore_pair_history(s, snap.history);
  // prepare() evaluated the forces without the tangential history; the next half-kick
  // must use the forces the snapshot was taken with.
  s.particles.fx = snap.particles.fx;
  s.particles.fy = snap.particles.fy;
  s.particles.t = snap.particles.t;
  return s;
}

}  // namespace fdem::fe2
