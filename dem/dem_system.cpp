#include "dem/dem_system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/neighbor_search.hpp"

namespace fdem::dem {
namespace {

constexpr int kPairStride = 9;  // friction, viscous, rolling, bond, sxx, sxy, syx, syy, broken

// Below this many blocks a step is a few microseconds of work, less than the cost of
// waking a second thread: run serially (same results, by construction).
constexpr int kMinParallelBlocks = 8;

int n_blocks(std::size_t n) { return static_cast<int>((n + kBlock - 1) / kBlock); }

// The block loop `for (int b = 0; b < nb; ++b) BODY`, in parallel when there are enough
// blocks and no parallel region is active. Why not `#pragma omp parallel for if (...)`: a
// false `if` still enters libgomp, and inside an active region (an RVE solved by one
// thread of the FE² Gauss-point loop) every such call builds a nested team: measured,
// 660,000 futex system calls and 17 % of an RVE solve's time. Why a macro and not a
// function taking a lambda: the lambda-wrapped bodies ran 8-10 % slower on the 10,000-disk
// benchmark (measured; the loop below is the code the pragma had before). Each block
// writes only its own slots, so both loops give the same bits.
#define FDEM_BLOCK_LOOP(nb, ...)                                                            \
  if ((nb) >= kMinParallelBlocks && !omp_in_parallel()) {                                   \
    _Pragma("omp parallel for schedule(static)") for (int b = 0; b < (nb); ++b) __VA_ARGS__ \
  } else {                                                                                  \
    for (int b = 0; b < (nb); ++b) __VA_ARGS__                                              \
  }

// Closest point of wall w to (x, y): returns the squared distance and the vector d from the
// wall point to the centre.
inline double wall_offset(const Wall& w, double x, double y, double& dx, double& dy) {
  const double ex = w.b.x() - w.a.x(), ey = w.b.y() - w.a.y();
  const double px = x - w.a.x(), py = y - w.a.y();
  double s = (px * ex + py * ey) / (ex * ex + ey * ey);
  if (!w.infinite) s = std::clamp(s, 0.0, 1.0);
  dx = px - s * ex;
  dy = py - s * ey;
  return dx * dx + dy * dy;
}

// First half of a velocity-Verlet step for one disk: v += dt/2 F/m, x += dt (v + L x).
// Accumulates the work of gravity and the largest displacement of the step.
inline void drift_one(int i, double hdt, double dt, const Mat2& L, bool affine, double gx,
                      double gy, double* __restrict x, double* __restrict y, double* __restrict vx,
                      double* __restrict vy, double* __restrict th, double* __restrict w,
                      const double* __restrict fx, const double* __restrict fy,
                      const double* __restrict tq, const double* __restrict im,
                      const double* __restrict iI, const double* __restrict m, DriftSums& acc) {
  vx[i] += hdt * fx[i] * im[i];
  vy[i] += hdt * fy[i] * im[i];
  w[i] += hdt * tq[i] * iI[i];
  double ux = dt * vx[i], uy = dt * vy[i];
  if (affine) {
    ux += dt * (L(0, 0) * x[i] + L(0, 1) * y[i]);
    uy += dt * (L(1, 0) * x[i] + L(1, 1) * y[i]);
  }
  x[i] += ux;
  y[i] += uy;
  th[i] += dt * w[i];
  acc.wg += m[i] * (gx * ux + gy * uy);  // exact work of gravity: m g . (x_{n+1} - x_n)
  acc.maxu2 = std::max(acc.maxu2, ux * ux + uy * uy);
}

// The partial sums one block of gather_and_kick adds up, in its slot of partial_: per wall
// the force on it and the energy dissipated at its contacts, then the dissipation of the
// local damping and the two sums of the fused drift.
struct GatherSums {
  double* at;
  std::size_t nw;
  static std::size_t stride(std::size_t n_walls) { return 3 * n_walls + 4; }
  double& wall_fx(std::size_t iw) const { return at[3 * iw]; }
  double& wall_fy(std::size_t iw) const { return at[3 * iw + 1]; }
  double& wall_dissipated(std::size_t iw) const { return at[3 * iw + 2]; }
  double& local_damping_dissipated() const { return at[3 * nw]; }
  double& drift_gravity_work() const { return at[3 * nw + 1]; }
  double& drift_max_u2() const { return at[3 * nw + 2]; }
};

// What a wall contact reads of the disks: position and radius (through the vectors: the
// fused drift writes the positions through its own pointers after the contacts), the
// velocities at the half step, and with energy tracking the forces of the last evaluation.
struct WallContactDisks {
  const double *x, *y, *r;
  const double *vx, *vy, *w, *m;
  const double *fx, *fy, *tq, *im, *iI;
};

// Disk i against wall iw: adds the contact's force and torque to (Fx, Fy, T) and to the
// wall's partial sums. A contact that has ended forgets its springs (with energy tracking
// the energy they held counts as dissipated).
template <bool Energy>
inline void wall_contact(int i, std::size_t iw, const Wall& wall, const WallGeom& geom,
                         const ContactLaw& law, double step, const WallContactDisks& d,
                         ContactState& s, double& Fx, double& Fy, double& T,
                         const GatherSums& sums) {
  double dx, dy;
  const double d2 = geom.offset(d.x[i], d.y[i], dx, dy);
  const double ri = d.r[i];
  if (d2 >= ri * ri) {
    if (s.ut != 0.0 || s.theta_r != 0.0) {
      if constexpr (Energy) {
        ContactForce lost;
        law.forget_energy(s, lost);
        sums.wall_dissipated(iw) += lost.d_friction + lost.d_rolling;
      }
      s = ContactState{};
    }
    return;
  }
  double nx, ny;
  const double dist = std::sqrt(d2);
  if (dist > 0) {
    nx = dx / dist;
    ny = dy / dist;
  } else {
    const Vec2 wn = wall.normal();
    nx = wn.x();
    ny = wn.y();
  }
  const double dvx = d.vx[i] - wall.velocity.x(), dvy = d.vy[i] - wall.velocity.y();
  ContactKinematics k;
  k.delta = ri - dist;
  k.vn = dvx * nx + dvy * ny;
  k.vt = -dvx * ny + dvy * nx - d.w[i] * ri;
  k.wrel = d.w[i];
  k.m_eff = d.m[i];
  k.r_eff = ri;
  if constexpr (Energy) {
    const double ux = dvx + 0.5 * step * d.fx[i] * d.im[i],
                 uy = dvy + 0.5 * step * d.fy[i] * d.im[i];
    const double wf = d.w[i] + 0.5 * step * d.tq[i] * d.iI[i];
    k.vn_full = ux * nx + uy * ny;
    k.vt_full = -ux * ny + uy * nx - wf * ri;
    k.wrel_full = wf;
  }
  const ContactForce f = law.force<Energy>(k, s, step);
  const double cfx = f.fn * nx - f.ft * ny, cfy = f.fn * ny + f.ft * nx;
  Fx += cfx;
  Fy += cfy;
  T += -ri * f.ft + f.mr;
  sums.wall_fx(iw) += cfx;
  sums.wall_fy(iw) += cfy;
  if constexpr (Energy)
    sums.wall_dissipated(iw) += f.d_friction + f.d_viscous + f.d_rolling + f.d_bond;
}

}  // namespace

double DemSystem::stable_time_step() const {
  // Two equal disks on a spring oscillate at omega = sqrt(2k/m); a dense packing raises the
  // highest frequency to about sqrt(8k/m) (several contacts, rotation through k_t), whose
  // central-difference limit 2/omega is 0.7 sqrt(m/k). We allow 0.3 sqrt(m_min/k_max):
  // a safety factor of about 2 on that, in the range docs/theory.md §2 recommends (0.1-0.2
  // typical).
  double kmax = std::max(law.p.kn, law.p.kt);
  if (!walls.empty()) kmax = std::max({kmax, wall_law.p.kn, wall_law.p.kt});
  double mmin =
      particles.m.empty() ? 0.0 : *std::min_element(particles.m.begin(), particles.m.end());
  return kmax > 0 ? 0.3 * std::sqrt(mmin / kmax) : 0.0;
}

void DemSystem::prepare() {
  const std::size_t n = particles.size();
  if (n == 0) throw InputError("the model has no particles");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(particles.r[i] > 0) || !(particles.m[i] > 0) || !std::isfinite(particles.x[i]) ||
        !std::isfinite(particles.y[i]))
      throw InputError("particle " + std::to_string(particles.id[i]) +
                       ": radius and mass must be > 0 and the position finite");
  }
  if (!(law.p.kn > 0)) throw InputError("contact normal stiffness kn must be > 0");
  if (!(law.p.kt >= 0)) throw InputError("contact tangential stiffness kt must be >= 0");
  if (!(dt > 0)) throw InputError("time step must be > 0");
  const double dt_max = stable_time_step();
  if (check_dt && dt > dt_max)
    throw InputError("time step " + core::fmt(dt) + " s is above the stable limit " +
                     core::fmt(dt_max) + " s (0.3 sqrt(m_min / k_max))");
  if (!(skin > 0)) throw InputError("neighbour skin must be > 0");
  if (!(local_damping >= 0 && local_damping < 1))
    throw InputError("local damping must be in [0, 1)");
  if (boundary == Boundary::Periodic) {
    if (!walls.empty()) throw InputError("walls cannot be used inside a periodic cell");
    if (gravity.squaredNorm() > 0) throw InputError("gravity cannot be used in a periodic cell");
    if (!(cell.h.determinant() > 0))
      throw InputError("periodic cell matrix must have a positive determinant");
    cell.set_h(cell.h);
  }
  if (boundary == Boundary::PeriodicX && !(cell.h(0, 0) > 0))
    throw InputError("periodic-x width must be > 0");
  for (std::size_t a = 0; a < walls.size(); ++a) {
    const Wall& w = walls[a];
    if (!((w.b - w.a).norm() > 0)) throw InputError("wall " + w.name + ": end points coincide");
    for (std::size_t b = 0; b < a; ++b) {
      // Collinear walls that share a stretch would push the same disks twice.
      const Wall& v = walls[b];
      const Vec2 e = (w.b - w.a).normalized();
      auto off = [&](const Vec2& p) {
        return std::abs(e.x() * (p - w.a).y() - e.y() * (p - w.a).x());
      };
      const double tol = 1e-9 * std::max(1.0, (w.b - w.a).norm());
      if (off(v.a) < tol && off(v.b) < tol) {
        double s0 = (v.a - w.a).dot(e), s1 = (v.b - w.a).dot(e);
        if (s0 > s1) std::swap(s0, s1);
        const double len = (w.b - w.a).norm();
        const bool overlap = w.infinite || v.infinite || (s1 > tol && s0 < len - tol);
        if (overlap)
          throw InputError("walls " + v.name + " and " + w.name +
                           " overlap (collinear and sharing a stretch)");
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      double dx, dy;
      const double d2 = wall_offset(w, particles.x[i], particles.y[i], dx, dy);
      if (d2 < 0.25 * particles.r[i] * particles.r[i])
        throw InputError("particle " + std::to_string(particles.id[i]) + " penetrates wall " +
                         w.name + " by more than half its radius at the start");
    }
  }
  rmin_ = *std::min_element(particles.r.begin(), particles.r.end());
  wall_state_.assign(walls.size() * n, ContactState{});
  funbal_.assign(n, 0.0);
  own_fx_.assign(n, 0.0);
  own_fy_.assign(n, 0.0);
  own_t_.assign(n, 0.0);
  partial_.assign(static_cast<std::size_t>(n_blocks(n)) *
                      std::max<std::size_t>(kPairStride, GatherSums::stride(walls.size())),
                  0.0);
  ledger_ = EnergyLedger{};
  pairs_ = PairList{};
  rebuild();
  if (!particles.ext_fx.empty() &&
      (particles.ext_fx.size() != n || particles.ext_fy.size() != n || particles.ext_t.size() != n))
    throw InputError("external force arrays (particles.ext_*) must have one entry per particle");
  if (before_forces) before_forces(true);
  compute_forces(false);
  prepared_ = true;
  const EnergyLedger e = energies();
  initial_energy_ = e.kinetic + e.elastic;
}

void DemSystem::rebuild() {
  Particles& p = particles;
  const std::size_t n = p.size();
  // 1. Wrap into the periodic domain (positions are left unwrapped between rebuilds).
  if (boundary == Boundary::PeriodicX) {
    const double w = cell.h(0, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (p.x[i] < 0.0 || p.x[i] >= w) p.x[i] -= w * std::floor(p.x[i] / w);
  } else if (boundary == Boundary::Periodic) {
    // Only disks outside the cell move (by whole cell vectors): the others keep their bits.
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 s = cell.hinv * Vec2(p.x[i], p.y[i]);
      const Vec2 shift(std::floor(s.x()), std::floor(s.y()));
      if (shift.x() == 0.0 && shift.y() == 0.0) continue;
      const Vec2 x = Vec2(p.x[i], p.y[i]) - cell.h * shift;
      p.x[i] = x.x();
      p.y[i] = x.y();
    }
  }
  const double rmax = *std::max_element(p.r.begin(), p.r.end());
  const BinGrid grid = make_bin_grid(p, boundary, cell, 2 * rmax + skin);
  bin_particles(p, grid, bin_);

  // 2. Reorder by bin for locality; old -> new index map for the history.
  std::vector<std::int32_t> new_index(n);
  for (std::size_t i = 0; i < n; ++i) new_index[i] = static_cast<std::int32_t>(i);
  if (reorder) {
    const auto perm = order_by_bin(bin_, grid.nx * grid.ny);
    p.permute(perm);
    std::vector<std::int32_t> nb(n);
    for (std::size_t k = 0; k < n; ++k) {
      new_index[perm[k]] = static_cast<std::int32_t>(k);
      nb[k] = bin_[perm[k]];
    }
    bin_.swap(nb);
    if (!wall_state_.empty()) {
      std::vector<ContactState> ws(wall_state_.size());
      for (std::size_t w = 0; w < walls.size(); ++w)
        for (std::size_t k = 0; k < n; ++k) ws[w * n + k] = wall_state_[w * n + perm[k]];
      wall_state_.swap(ws);
    }
  }

  // 3. New list; bonded pairs are kept whatever their distance.
  PairList old = std::move(pairs_);
  pairs_ = PairList{};
  std::vector<std::vector<std::int32_t>> forced;
  bool any_bond = false;
  for (const auto& s : old.state) any_bond |= s.bonded != 0;
  if (any_bond) {
    forced.resize(n);
    for (std::size_t i = 0; i + 1 < old.start.size(); ++i)
      for (std::int32_t q = old.start[i]; q < old.start[i + 1]; ++q)
        if (old.state[q].bonded) {
          const auto a = new_index[i], b = new_index[old.j[q]];
          forced[std::min(a, b)].push_back(std::max(a, b));
        }
  }
  build_pairs(p, grid, bin_, boundary, cell, skin, forced, pairs_);
  pairs_.state.assign(pairs_.size(), ContactState{});

  // 4. Carry the history of every pair that has one.
  for (std::size_t i = 0; i + 1 < old.start.size(); ++i)
    for (std::int32_t q = old.start[i]; q < old.start[i + 1]; ++q) {
      const ContactState& s = old.state[q];
      if (s.ut == 0.0 && s.theta_r == 0.0 && !s.bonded && !s.cohesive) continue;
      const auto a = new_index[i], b = new_index[old.j[q]];
      const auto k = pairs_.find(std::min(a, b), std::max(a, b));
      if (k < 0) continue;  // out of range: the contact is open and its history void
      // If reordering swapped the roles of i and j, n and t flip: the sliding velocity and
      // so u_t are unchanged, the relative rotation theta_r changes sign.
      ContactState t = s;
      if (a > b) t.theta_r = -s.theta_r;
      pairs_.state[k] = t;
    }
  pairs_.resize_results();
  drift_bound_ = 0.0;
  href_ = cell.h;
  ++rebuilds_;
  rebuild_requested_ = false;
}

Vec2 DemSystem::branch(std::size_t q, std::int32_t i) const {
  const auto j = pairs_.j[q];
  Vec2 d(particles.x[j] - particles.x[i], particles.y[j] - particles.y[i]);
  if (boundary != Boundary::Open) d += cell.h * Vec2(pairs_.sx[q], pairs_.sy[q]);
  return d;
}

template <Boundary B, bool Energy, bool Stress, bool Scaled, bool Plain>
void DemSystem::pair_forces() {
  const Particles& p = particles;
  const std::size_t n = p.size();
  const int nb = n_blocks(n);
  const double* __restrict px = p.x.data();
  const double* __restrict py = p.y.data();
  const double* __restrict pvx = p.vx.data();
  const double* __restrict pvy = p.vy.data();
  const double* __restrict pw = p.omega.data();
  const double* __restrict pr = p.r.data();
  const double* __restrict pm = p.m.data();
  const double* __restrict pfx = p.fx.data();  // forces of the previous step (energy only)
  const double* __restrict pfy = p.fy.data();
  const double* __restrict ptq = p.t.data();
  const double* __restrict pim = p.inv_m.data();
  const double* __restrict piI = p.inv_I.data();
  const std::int32_t* __restrict start = pairs_.start.data();
  const std::int32_t* __restrict pj = pairs_.j.data();
  const std::int8_t* __restrict psx = pairs_.sx.data();
  const std::int8_t* __restrict psy = pairs_.sy.data();
  ContactState* __restrict st = pairs_.state.data();
  double* __restrict ofx = pairs_.fx.data();
  double* __restrict ofy = pairs_.fy.data();
  // Sum over the pairs where i is first. Without energy tracking nothing reads the previous
  // forces during this pass, so the sum goes straight into F (one array stream less).
  double* __restrict own_fx = Energy ? own_fx_.data() : particles.fx.data();
  double* __restrict own_fy = Energy ? own_fy_.data() : particles.fy.data();
  double* __restrict own_t = Energy ? own_t_.data() : particles.t.data();
  double* __restrict otj = pairs_.tj.data();
  const Mat2 h = cell.h, L = cell.L;
  const double step = force_dt_;
  const ContactLaw& lw = law;
  // Contact cohesion attracts pairs up to this gap (0 without it).
  const double cohesion_gap =
      !Plain && lw.p.contact_cohesion > 0.0 ? lw.p.contact_cohesion / lw.p.kn : 0.0;
  // Pairs marked cohesive lose the mark when they open (only a cohesion that does not re-form).
  const bool marks = !Plain && lw.p.contact_cohesion > 0.0 && !lw.p.cohesion_reforms;
  const bool has_rolling = !Plain && law.p.kr > 0;
  double* part = partial_.data();
  const double* __restrict scale = Scaled ? pair_scale.data() : nullptr;

  FDEM_BLOCK_LOOP(nb, {
    double acc[kPairStride] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const int i_end = std::min<int>((b + 1) * kBlock, static_cast<int>(n));
    for (int i = b * kBlock; i < i_end; ++i) {
      const double xi = px[i], yi = py[i], ri = pr[i], mi = pm[i];
      const double vxi = pvx[i], vyi = pvy[i], wi = pw[i];
      double sfx = 0, sfy = 0, st_i = 0;
      for (std::int32_t q = start[i]; q < start[i + 1]; ++q) {
        const std::int32_t j = pj[q];
        double dx = px[j] - xi, dy = py[j] - yi;
        if constexpr (B == Boundary::PeriodicX) {
          dx += psx[q] * h(0, 0);
        } else if constexpr (B == Boundary::Periodic) {
          dx += psx[q] * h(0, 0) + psy[q] * h(0, 1);
          dy += psx[q] * h(1, 0) + psy[q] * h(1, 1);
        }
        const double rs = ri + pr[j];
        const double d2 = dx * dx + dy * dy;
        ContactState& s = st[q];
        const double reach = rs + cohesion_gap;
        if (d2 >= reach * reach && !s.bonded) {  // open: the common case for a Verlet list
          if (s.ut != 0.0 || s.theta_r != 0.0 || (marks && s.cohesive)) {  // write only if needed
            if constexpr (Energy) {
              ContactForce lost;
              lw.forget_energy(s, lost);
              acc[0] += lost.d_friction;
              acc[2] += lost.d_rolling;
            }
            s = ContactState{};
          }
          ofx[q] = ofy[q] = otj[q] = 0.0;
          continue;
        }
        const double d = std::sqrt(d2);
        const double inv = 1.0 / d;
        const double nx = dx * inv, ny = dy * inv;
        double dvx = pvx[j] - vxi, dvy = pvy[j] - vyi;
        if constexpr (B == Boundary::Periodic) {  // affine part of the relative velocity: L l
          dvx += L(0, 0) * dx + L(0, 1) * dy;
          dvy += L(1, 0) * dx + L(1, 1) * dy;
        }
        const double rj = pr[j], mj = pm[j];
        ContactKinematics k;
        k.delta = rs - d;
        k.vn = dvx * nx + dvy * ny;
        k.vt = -dvx * ny + dvy * nx - (wi * ri + pw[j] * rj);
        k.wrel = pw[j] - wi;
        k.m_eff = mi * mj / (mi + mj);
        k.r_eff = has_rolling ? ri * rj / rs : 0.0;
        if constexpr (Energy) {
          // Full-step velocities predicted with the previous accelerations (see ContactKinematics).
          const double pvxj = pvx[j] + 0.5 * step * pfx[j] * pim[j],
                       pvyj = pvy[j] + 0.5 * step * pfy[j] * pim[j];
          const double pvxi = vxi + 0.5 * step * pfx[i] * pim[i],
                       pvyi = vyi + 0.5 * step * pfy[i] * pim[i];
          const double pwj = pw[j] + 0.5 * step * ptq[j] * piI[j],
                       pwi = wi + 0.5 * step * ptq[i] * piI[i];
          double ux = pvxj - pvxi, uy = pvyj - pvyi;
          if constexpr (B == Boundary::Periodic) {
            ux += L(0, 0) * dx + L(0, 1) * dy;
            uy += L(1, 0) * dx + L(1, 1) * dy;
          }
          k.vn_full = ux * nx + uy * ny;
          k.vt_full = -ux * ny + uy * nx - (pwi * ri + pwj * rj);
          k.wrel_full = pwj - pwi;
        }
        ContactForce f = lw.force<Energy, !Plain, !Plain>(k, s, step);
        if constexpr (Scaled) {
          const double w = scale[q];
          f.fn *= w;
          f.ft *= w;
          f.mr *= w;
          f.d_friction *= w;
          f.d_viscous *= w;
          f.d_rolling *= w;
          f.d_bond *= w;
        }
        const double fx = f.fn * nx - f.ft * ny;
        const double fy = f.fn * ny + f.ft * nx;
        ofx[q] = fx;
        ofy[q] = fy;
        otj[q] = -rj * f.ft + f.mr;
        sfx -= fx;
        sfy -= fy;
        st_i += -ri * f.ft - f.mr;
        if constexpr (Energy) {
          acc[0] += f.d_friction;
          acc[1] += f.d_viscous;
          acc[2] += f.d_rolling;
          acc[3] += f.d_bond;
        }
        if constexpr (Stress) {
          acc[4] += fx * dx;
          acc[5] += fx * dy;
          acc[6] += fy * dx;
          acc[7] += fy * dy;
        }
        if (f.broke) acc[8] += 1.0;
      }
      own_fx[i] = sfx;
      own_fy[i] = sfy;
      own_t[i] = st_i;
    }
    for (int k = 0; k < kPairStride; ++k) part[b * kPairStride + k] = acc[k];
  })
  // Fixed-order sums over blocks.
  double tot[kPairStride] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int b = 0; b < nb; ++b)
    for (int k = 0; k < kPairStride; ++k) tot[k] += part[b * kPairStride + k];
  if constexpr (Energy) {
    ledger_.dissipated_friction += tot[0];
    ledger_.dissipated_viscous += tot[1];
    ledger_.dissipated_rolling += tot[2];
    ledger_.dissipated_bonds += tot[3];
  }
  if constexpr (Stress) {
    const double a = cell.area();
    // sigma = -(1/A) sum f (x) l   (f on j, l = x_j - x_i): compression negative
    stress_ << -tot[4] / a, -tot[5] / a, -tot[6] / a, -tot[7] / a;
  }
  broken_bonds_ += static_cast<std::int64_t>(tot[8]);
}

template <bool Energy>
void DemSystem::gather_and_kick(bool kick) {
  Particles& p = particles;
  const std::size_t n = p.size();
  const int nb = n_blocks(n);
  const std::size_t nw = walls.size();
  const std::int32_t* __restrict rstart = pairs_.rstart.data();
  const std::int32_t* __restrict rpair = pairs_.rpair.data();
  const double* __restrict qfx = pairs_.fx.data();
  const double* __restrict qfy = pairs_.fy.data();
  const double* ofx = own_fx_.data();  // (Energy only: otherwise the sums are in fx, fy, t)
  const double* ofy = own_fy_.data();
  const double* ot = own_t_.data();
  const double* __restrict qtj = pairs_.tj.data();
  double* __restrict fx = p.fx.data();
  double* __restrict fy = p.fy.data();
  double* __restrict tq = p.t.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict w = p.omega.data();
  const double* __restrict im = p.inv_m.data();
  const double* __restrict iI = p.inv_I.data();
  const double* __restrict m = p.m.data();
  const double gx = gravity.x(), gy = gravity.y();
  const bool has_ext = !p.ext_fx.empty();
  const double* efx = has_ext ? p.ext_fx.data() : nullptr;
  const double* efy = has_ext ? p.ext_fy.data() : nullptr;
  const double* et = has_ext ? p.ext_t.data() : nullptr;
  const double hdt = 0.5 * dt;
  const double alpha = local_damping;
  const std::size_t stride = GatherSums::stride(nw);
  double* part = partial_.data();
  const Wall* wl = walls.data();
  wall_geom_.clear();  // capacity kept: no allocation after the first step
  for (const auto& w : walls) wall_geom_.emplace_back(w);
  const WallGeom* wg = wall_geom_.data();
  ContactState* ws = wall_state_.data();
  const ContactLaw& wlaw = wall_law;
  const double step = force_dt_;

  // Fused drift of the next step (see advance()).
  const bool fuse = kick && fuse_next_;
  const Mat2 Lnext = cell.L;
  const bool affine = boundary == Boundary::Periodic && Lnext.squaredNorm() > 0;
  double* __restrict px = p.x.data();
  double* __restrict py = p.y.data();
  double* __restrict th = p.theta.data();

  FDEM_BLOCK_LOOP(nb, {
    // Made per block, a local of the region's body: its pointers stay in registers (made
    // once before the region, the loop ran 3 % more instructions under callgrind).
    const WallContactDisks disks{p.x.data(), p.y.data(), p.r.data(), vx, vy, w,
                                 m,          fx,         fy,         tq, im, iI};
    const GatherSums sums{part + b * stride, nw};
    for (std::size_t k = 0; k < stride; ++k) sums.at[k] = 0.0;
    DriftSums ds;
    const int i_end = std::min<int>((b + 1) * kBlock, static_cast<int>(n));
    for (int i = b * kBlock; i < i_end; ++i) {
      double Fx, Fy, T;
      if constexpr (Energy) {
        Fx = ofx[i];
        Fy = ofy[i];
        T = ot[i];
      } else {
        Fx = fx[i];
        Fy = fy[i];
        T = tq[i];
      }
      for (std::int32_t k = rstart[i]; k < rstart[i + 1]; ++k) {
        const std::int32_t q = rpair[k];
        Fx += qfx[q];
        Fy += qfy[q];
        T += qtj[q];
      }
      for (std::size_t iw = 0; iw < nw; ++iw)
        wall_contact<Energy>(i, iw, wl[iw], wg[iw], wlaw, step, disks, ws[iw * n + i], Fx, Fy, T,
                             sums);
      Fx += m[i] * gx;
      Fy += m[i] * gy;
      if (efx) {
        Fx += efx[i];
        Fy += efy[i];
        T += et[i];
      }
      double dFx = 0, dFy = 0, dT = 0;
      if (alpha > 0) {                              // Cundall: F - alpha |F| sign(v), per component
        funbal_[i] = std::sqrt(Fx * Fx + Fy * Fy);  // fx, fy will hold the damped force
        dFx = std::copysign(alpha * std::fabs(Fx), vx[i]);
        dFy = std::copysign(alpha * std::fabs(Fy), vy[i]);
        dT = std::copysign(alpha * std::fabs(T), w[i]);
        Fx -= dFx;
        Fy -= dFy;
        T -= dT;
      }
      fx[i] = Fx;
      fy[i] = Fy;
      tq[i] = T;
      if (kick) {
        vx[i] += hdt * Fx * im[i];
        vy[i] += hdt * Fy * im[i];
        w[i] += hdt * T * iI[i];
      }
      // The damping force acts over [n+1/2, n+3/2]: its power is taken with v_{n+1}.
      if constexpr (Energy)
        if (alpha > 0)
          sums.local_damping_dissipated() += (dFx * vx[i] + dFy * vy[i] + dT * w[i]) * step;
      // Fused first half of the next step (same operations as the drift pass: same bits).
      if (fuse)
        drift_one(i, hdt, dt, Lnext, affine, gx, gy, px, py, vx, vy, th, w, fx, fy, tq, im, iI, m,
                  ds);
    }
    if (fuse) {
      sums.drift_gravity_work() = ds.wg;
      sums.drift_max_u2() = ds.maxu2;
    }
  })
  auto& old = wall_force_old_;
  old.resize(nw);
  for (std::size_t iw = 0; iw < nw; ++iw) {
    old[iw] = walls[iw].force;
    walls[iw].force.setZero();
  }
  double d_local = 0, d_wall = 0;
  drift_sums_ = DriftSums{};
  for (int b = 0; b < nb; ++b) {
    const GatherSums sums{part + b * stride, nw};
    for (std::size_t iw = 0; iw < nw; ++iw) {
      walls[iw].force += Vec2(sums.wall_fx(iw), sums.wall_fy(iw));
      d_wall += sums.wall_dissipated(iw);
    }
    d_local += sums.local_damping_dissipated();
    if (fuse) {
      drift_sums_.wg += sums.drift_gravity_work();
      drift_sums_.maxu2 = std::max(drift_sums_.maxu2, sums.drift_max_u2());
    }
  }
  if constexpr (Energy) {
    ledger_.dissipated_local_damping += d_local;
    // Wall contact dissipation is not split by kind; friction is by far the largest part.
    ledger_.dissipated_friction += d_wall;
    if (kick)  // trapezoidal work of the wall forces over the step just taken
      for (std::size_t iw = 0; iw < nw; ++iw)
        ledger_.work_walls += 0.5 * (old[iw] + walls[iw].force).dot(walls[iw].velocity) * dt;
  }
}

template <Boundary B>
void DemSystem::pair_forces_of() {
  constexpr bool S = B == Boundary::Periodic;  // the cell stress is needed by the servo
  const bool e = track_energy;
  // Plain: neither contact cohesion nor rolling resistance, whose branches are then left out.
  if (law.p.contact_cohesion == 0.0 && !(law.p.kr > 0)) {
    if (pair_scale.empty())
      e ? pair_forces<B, true, S, false, true>() : pair_forces<B, false, S, false, true>();
    else
      e ? pair_forces<B, true, S, true, true>() : pair_forces<B, false, S, true, true>();
  } else if (pair_scale.empty()) {
    e ? pair_forces<B, true, S, false, false>() : pair_forces<B, false, S, false, false>();
  } else {
    e ? pair_forces<B, true, S, true, false>() : pair_forces<B, false, S, true, false>();
  }
}

void DemSystem::compute_forces(bool kick) {
  // The evaluation in prepare() is at t = 0: no time has passed, springs must not advance.
  force_dt_ = kick ? dt : 0.0;
  if (!pair_scale.empty() && pair_scale.size() != pairs_.size())
    throw InputError("pair_scale has " + std::to_string(pair_scale.size()) + " entries for " +
                     std::to_string(pairs_.size()) + " pairs");
  switch (boundary) {
    case Boundary::Open:
      pair_forces_of<Boundary::Open>();
      break;
    case Boundary::PeriodicX:
      pair_forces_of<Boundary::PeriodicX>();
      break;
    case Boundary::Periodic:
      pair_forces_of<Boundary::Periodic>();
      break;
  }
  // A fused next drift needs the velocity gradient of the next step, which the servo
  // sets from the stress just computed (what the start of the next step would do).
  if (kick && fuse_next_ && boundary == Boundary::Periodic)
    cell.update_velocity_gradient(stress_, dt);
  track_energy ? gather_and_kick<true>(kick) : gather_and_kick<false>(kick);
}

void DemSystem::refresh_forces() {
  if (!prepared_) throw InputError("refresh_forces() needs prepare() first");
  if (before_forces) before_forces(true);
  compute_forces(false);
}

void DemSystem::step() { advance(1); }

void DemSystem::run(std::int64_t n) { advance(n); }

// n velocity-Verlet steps. Between two steps of one call, the first half of the next step
// (kick + drift) is fused into the last pass of the current one, saving a pass over the
// particles; the arithmetic is the same, so the results are the same bits as n calls of
// step(). After the call the state is at a full step (v_{n+1}), as queries expect.
void DemSystem::advance(std::int64_t nsteps) {
  if (!prepared_) prepare();
  Particles& p = particles;
  const std::size_t n = p.size();
  const int nb = n_blocks(n);
  for (std::int64_t k = 0; k < nsteps; ++k) {
    DriftSums sums;
    if (drifted_) {  // done at the end of the previous step, with the servo updated there
      sums = drift_sums_;
      drifted_ = false;
    } else {
      if (boundary == Boundary::Periodic) cell.update_velocity_gradient(stress_, dt);
      for (auto& w : walls) w.update_servo();
      const Mat2 L = cell.L;
      const bool affine = boundary == Boundary::Periodic && L.squaredNorm() > 0;
      const double gx = gravity.x(), gy = gravity.y(), hdt = 0.5 * dt, step_dt = dt;
      double* part = partial_.data();
      double* __restrict x = p.x.data();
      double* __restrict y = p.y.data();
      double* __restrict vx = p.vx.data();
      double* __restrict vy = p.vy.data();
      double* __restrict th = p.theta.data();
      double* __restrict w = p.omega.data();
      const double* __restrict fx = p.fx.data();
      const double* __restrict fy = p.fy.data();
      const double* __restrict tq = p.t.data();
      const double* __restrict im = p.inv_m.data();
      const double* __restrict iI = p.inv_I.data();
      const double* __restrict m = p.m.data();
      FDEM_BLOCK_LOOP(nb, {
        DriftSums ds;
        const int i_end = std::min<int>((b + 1) * kBlock, static_cast<int>(n));
        for (int i = b * kBlock; i < i_end; ++i)
          drift_one(i, hdt, step_dt, L, affine, gx, gy, x, y, vx, vy, th, w, fx, fy, tq, im, iI, m,
                    ds);
        part[2 * b] = ds.wg;
        part[2 * b + 1] = ds.maxu2;
      })
      for (int b = 0; b < nb; ++b) {
        sums.wg += part[2 * b];
        sums.maxu2 = std::max(sums.maxu2, part[2 * b + 1]);
      }
    }
    // A disk that moves more than half the smallest radius in one step can jump over a
    // contact (or through a wall) unseen: stop instead of giving silently wrong physics.
    if (!(sums.maxu2 <= 0.25 * rmin_ * rmin_))
      throw RunError("a disk moved " + core::fmt(std::sqrt(sums.maxu2)) +
                     " m in one step at step " + std::to_string(steps_ + 1) +
                     ", more than half the smallest radius (" + core::fmt(0.5 * rmin_) +
                     " m): velocities are too high for dt, or the run blew up");
    const Mat2 L = cell.L;  // the velocity gradient of this step's drift
    const Mat2 stress_before = stress_;
    const double area_before = boundary == Boundary::Periodic ? cell.area() : 0.0;
    if (boundary == Boundary::Periodic) cell.advance(dt);
    for (auto& wall : walls) wall.advance(dt);
    time_ += dt;
    ++steps_;

    // Rebuild when two particles may have closed the skin. No disk moved more than the sum
    // over the steps since the last rebuild of the largest step displacement (a bound that
    // needs no reference positions to read); the periodic images moved with the cell vectors.
    drift_bound_ += std::sqrt(sums.maxu2);
    double drift = 2 * drift_bound_;
    if (boundary == Boundary::Periodic)
      drift += (cell.h - href_).col(0).norm() + (cell.h - href_).col(1).norm();
    if (drift > skin || rebuild_requested_) rebuild();
    fuse_next_ = k + 1 < nsteps && !rebuild_requested_;
    if (before_forces) before_forces(false);
    compute_forces(true);
    if (fuse_next_) {
      for (auto& w : walls) w.update_servo();  // what the next step would do first
      drifted_ = true;
    }
    if (track_energy) {
      ledger_.work_gravity += sums.wg;
      if (boundary == Boundary::Periodic) {
        // Boundary work on the assembly, A sigma : L dt (trapezoid in sigma and A).
        const double a = 0.5 * (area_before + cell.area());
        const Mat2 s = 0.5 * (stress_before + stress_);
        ledger_.work_cell += a * (s.array() * L.array()).sum() * dt;
      }
    }
  }
}

EnergyLedger DemSystem::energies() const {
  EnergyLedger e = ledger_;
  const Particles& p = particles;
  const std::size_t n = p.size();
  double ek = 0, el = 0;
  for (std::size_t i = 0; i < n; ++i)
    ek += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
          0.25 * p.m[i] * p.r[i] * p.r[i] * p.omega[i] * p.omega[i];  // I = m r^2 / 2
  for (std::size_t i = 0; i + 1 < pairs_.start.size(); ++i)
    for (std::int32_t q = pairs_.start[i]; q < pairs_.start[i + 1]; ++q) {
      const auto j = pairs_.j[q];
      const double delta = p.r[i] + p.r[j] - branch(q, static_cast<std::int32_t>(i)).norm();
      el += law.elastic_energy(delta, pairs_.state[q]);
    }
  for (std::size_t iw = 0; iw < walls.size(); ++iw)
    for (std::size_t i = 0; i < n; ++i) {
      const ContactState& s = wall_state_[iw * n + i];
      double dx, dy;
      const double d = std::sqrt(wall_offset(walls[iw], p.x[i], p.y[i], dx, dy));
      el += wall_law.elastic_energy(p.r[i] - d, s);
    }
  e.kinetic = ek;
  e.elastic = el;
  return e;
}

Mat2 DemSystem::stress(double area) const {
  const double a = area > 0 ? area : cell.area();
  Mat2 s = Mat2::Zero();
  for (std::size_t i = 0; i + 1 < pairs_.start.size(); ++i)
    for (std::int32_t q = pairs_.start[i]; q < pairs_.start[i + 1]; ++q) {
      const Vec2 l = branch(q, static_cast<std::int32_t>(i));
      s += Vec2(pairs_.fx[q], pairs_.fy[q]) * l.transpose();
    }
  return -s / a;
}

std::vector<ContactRecord> DemSystem::contacts() const {
  std::vector<ContactRecord> out;
  for (std::size_t i = 0; i + 1 < pairs_.start.size(); ++i)
    for (std::int32_t q = pairs_.start[i]; q < pairs_.start[i + 1]; ++q) {
      const Vec2 f(pairs_.fx[q], pairs_.fy[q]);
      const Vec2 l = branch(q, static_cast<std::int32_t>(i));
      const auto j = pairs_.j[q];
      const bool touching = l.norm() < particles.r[i] + particles.r[j];
      if (!touching && !pairs_.state[q].bonded) continue;
      const Vec2 nrm = l.normalized();
      const Vec2 t(-nrm.y(), nrm.x());
      out.push_back({static_cast<std::int32_t>(i), j, nrm, l, f.dot(nrm), f.dot(t),
                     pairs_.state[q].bonded != 0});
    }
  return out;
}

double DemSystem::coordination_number() const {
  return particles.size() ? 2.0 * static_cast<double>(contacts().size()) / particles.size() : 0.0;
}

double DemSystem::unbalanced_force_ratio() const {
  const auto c = contacts();
  if (c.empty()) return 0.0;
  double fc = 0, fu = 0;
  for (const auto& k : c) fc += std::hypot(k.fn, k.ft);
  if (local_damping > 0) {
    for (double f : funbal_) fu += f;
  } else {
    for (std::size_t i = 0; i < particles.size(); ++i)
      fu += std::hypot(particles.fx[i], particles.fy[i]);
  }
  return (fu / particles.size()) / (fc / c.size());
}

template <class Mark>
std::int64_t DemSystem::mark_pairs(Mark mark) {
  std::int64_t made = 0;
  for (std::size_t i = 0; i + 1 < pairs_.start.size(); ++i)
    for (std::int32_t q = pairs_.start[i]; q < pairs_.start[i + 1]; ++q) {
      const auto j = pairs_.j[q];
      const double gap =
          branch(q, static_cast<std::int32_t>(i)).norm() - particles.r[i] - particles.r[j];
      made += mark(gap, std::min(particles.r[i], particles.r[j]), pairs_.state[q]);
    }
  return made;
}

std::int64_t DemSystem::bond_contacts(double gap_tolerance) {
  return mark_pairs([&](double gap, double r_min, ContactState& st) {
    if (gap >= gap_tolerance * r_min || st.bonded) return false;
    st.bonded = 1;
    return true;
  });
}

std::int64_t DemSystem::make_contacts_cohesive() {
  const double range = law.p.kn > 0 ? law.p.contact_cohesion / law.p.kn : 0.0;
  return mark_pairs([&](double gap, double, ContactState& st) {
    if (gap >= range || st.bonded || st.cohesive) return false;
    st.cohesive = 1;
    return true;
  });
}

Wall DemSystem::remove_wall(const std::string& name) {
  const auto it =
      std::find_if(walls.begin(), walls.end(), [&](const Wall& w) { return w.name == name; });
  if (it == walls.end()) throw InputError("remove_wall: no wall named \"" + name + "\"");
  const auto iw = static_cast<std::size_t>(it - walls.begin());
  const std::size_t n = particles.size();
  if (wall_state_.size() == walls.size() * n && n > 0) {  // prepared: drop its contacts
    double el = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double dx, dy;
      const double d = std::sqrt(wall_offset(*it, particles.x[i], particles.y[i], dx, dy));
      el += wall_law.elastic_energy(particles.r[i] - d, wall_state_[iw * n + i]);
    }
    ledger_.work_walls -= el;
    const auto first = wall_state_.begin() + static_cast<std::ptrdiff_t>(iw * n);
    wall_state_.erase(first, first + static_cast<std::ptrdiff_t>(n));
  }
  Wall removed = *it;
  walls.erase(it);
  return removed;
}

std::int64_t DemSystem::bonded_count() const {
  std::int64_t c = 0;
  for (const auto& s : pairs_.state) c += s.bonded;
  return c;
}

DemSystem::Overlap DemSystem::worst_overlap() const {
  Overlap worst;
  for (std::size_t i = 0; i + 1 < pairs_.start.size(); ++i)
    for (std::int32_t q = pairs_.start[i]; q < pairs_.start[i + 1]; ++q) {
      const auto j = pairs_.j[q];
      const double delta =
          particles.r[i] + particles.r[j] - branch(q, static_cast<std::int32_t>(i)).norm();
      const double rel = delta / std::min(particles.r[i], particles.r[j]);
      if (rel > worst.relative) worst = {static_cast<std::int32_t>(i), j, rel};
    }
  return worst;
}

}  // namespace fdem::dem
