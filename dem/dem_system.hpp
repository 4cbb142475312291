#pragma once
// A DEM model and its explicit time loop (docs/theory.md §2): velocity Verlet
//   v += dt/2 F/m;  x += dt (v + L x);  forces(x, v);  v += dt/2 F/m
// with OpenMP in every pass and results that do not depend on the number of threads:
// contact forces go to a per-pair array, each particle sums its pairs in a fixed order,
// and every reduction (energies, stress, wall forces) is summed over fixed blocks of
// particles in block order.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/energy.hpp"
#include "dem/pair_list.hpp"
#include "dem/particles.hpp"
#include "dem/periodic_cell.hpp"
#include "dem/walls.hpp"

namespace fdem::dem {

inline constexpr int kBlock = 256;  // particles per reduction block (fixed: determinism)
// Largest overlap / smaller radius two disks (or a disk and an FE edge) may have: more is
// refused at the start (InputError) and stops a run (RunError: disks pass through each other).
inline constexpr double kMaxRelativeOverlap = 0.5;

// The same with the wall's geometry unpacked once per step (hot loop).
struct WallGeom {
  double ax, ay, ex, ey, inv_len2;
  bool infinite;
  explicit WallGeom(const Wall& w)
      : ax(w.a.x()),
        ay(w.a.y()),
        ex(w.b.x() - w.a.x()),
        ey(w.b.y() - w.a.y()),
        inv_len2(1.0 / (ex * ex + ey * ey)),
        infinite(w.infinite) {}
  inline double offset(double x, double y, double& dx, double& dy) const {
    const double px = x - ax, py = y - ay;
    double s = (px * ex + py * ey) * inv_len2;
    if (!infinite) s = std::clamp(s, 0.0, 1.0);
    dx = px - s * ex;
    dy = py - s * ey;
    return dx * dx + dy * dy;
  }
};

// Reductions of the drift half-step: work of gravity, largest squared displacement.
struct DriftSums {
  double wg = 0, maxu2 = 0;
};

// One contact of the network, for output and analysis.
struct ContactRecord {
  std::int32_t i, j;  // particle indices (current storage order)
  Vec2 normal;        // from i to j
  Vec2 branch;        // l = x_j - x_i (minimum image)
  double fn, ft;      // normal and tangential force on j
  bool bonded;
};

class DemSystem {
 public:
  // --- model (set before prepare(); walls and cell control may change between steps) ---
  Particles particles;
  ContactLaw law;       // disk-disk
  ContactLaw wall_law;  // disk-wall
  std::vector<Wall> walls;
  Boundary boundary = Boundary::Open;
  PeriodicCell cell;  // used by PeriodicX (width h(0,0)) and Periodic
  Vec2 gravity = Vec2::Zero();
  double dt = 0;
  double skin = 0;
  double local_damping = 0;  // Cundall's alpha in [0, 1)
  bool track_energy = true;  // dissipation and work integrals (costs a little per step)
  bool reorder = true;       // sort particles by bin at each rebuild (locality)
  // Called once per force evaluation, after the drift (and any rebuild/reordering) and
  // before the forces: a coupling sets particles.ext_* here from the new positions and
  // the half-step velocities. `initial` is true for the evaluation of prepare() (t = 0).
  std::function<void(bool initial)> before_forces;
  // Optional scale of each disk-disk force (a coupling's energy weights, docs/theory.md §5):
  // empty = 1 everywhere (the default path, unchanged). Otherwise one entry per pair of
  // pairs(), which is rebuilt from time to time: a coupling refills it in before_forces when
  // rebuilds() has changed. Force, moment and dissipation of pair q are multiplied by it.
  std::vector<double> pair_scale;
  // Refuse a time step above stable_time_step() in prepare(). A coupling that weights the
  // masses checks its own, weighted limit and turns this off.
  bool check_dt = true;

  // Largest time step the law allows: 2 sqrt(m_min / k_max) / ... see stable_time_step().
  double stable_time_step() const;
  // Checks the model, wraps positions, builds the neighbour list, evaluates forces and
  // records the initial energy. Throws InputError on an inconsistent model.
  void prepare();
  void step();
  void run(std::int64_t n);  // n steps, the same bits as n calls of step(), a little faster
  // Evaluates the forces again at the current state without advancing time (after bonding
  // or moving disks between prepare() and the first step, so that the first half-kick
  // uses the forces of the state it starts from).
  void refresh_forces();
  // Rebuild at the next step whatever the displacements (tests, after editing particles).
  void request_rebuild() { rebuild_requested_ = true; }
  // Takes the wall `name` out between steps (a gate lifted at once) and returns it. Its
  // contacts go with it; the elastic energy they held leaves the model as negative work of
  // the walls, so the energy balance still closes. Throws InputError for an unknown name.
  Wall remove_wall(const std::string& name);

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t rebuilds() const { return rebuilds_; }
  const PairList& pairs() const { return pairs_; }
  // For restoring saved contact history only (packing.hpp); forces are not recomputed.
  PairList& mutable_pairs() { return pairs_; }

  // --- measurements (deterministic sums) ---
  EnergyLedger energies() const;
  double initial_energy() const { return initial_energy_; }
  // Love-Weber stress sigma = -(1/A) sum_c f_c (x) l_c (Nguyen et al. 2021, eq. 6), tension
  // positive; A is the cell area (Periodic) or `area` if given. Contacts only (no kinetic term).
  Mat2 stress(double area = 0) const;
  Mat2 last_stress() const { return stress_; }  // from the last force evaluation
  double coordination_number() const;           // 2 (contacts) / particles
  double unbalanced_force_ratio() const;        // mean |F_net| / mean |f_contact|
  std::vector<ContactRecord> contacts() const;  // active (touching or bonded) contacts
  // Bonds every pair whose gap is below `gap_tolerance` times the smaller radius.
  std::int64_t bond_contacts(double gap_tolerance);
  // Marks every unbonded pair within the contact cohesion's range f_c / k_n as cohesive
  // (ContactParams::cohesion_reforms = false: the pairs that carry f_c until they let go);
  // returns how many were marked.
  std::int64_t make_contacts_cohesive();
  std::int64_t bonded_count() const;
  std::int64_t broken_bonds() const { return broken_bonds_; }
  // Largest overlap / smaller radius among active contacts (blow-up detector).
  double max_relative_overlap() const { return worst_overlap().relative; }
  // The listed pair of largest overlap / smaller radius (i = j = -1 and 0 if none overlaps).
  struct Overlap {
    std::int32_t i = -1, j = -1;  // particle indices (current storage order)
    double relative = 0;
  };
  Overlap worst_overlap() const;
  // Wall contact states, wall_state()[w * N + i].
  const std::vector<ContactState>& wall_state() const { return wall_state_; }

 private:
  friend struct SystemCheckpointAccess;  // dem_checkpoint.cpp: saves and restores the state
  void advance(std::int64_t n);
  void rebuild();
  void compute_forces(bool kick);
  template <Boundary B, bool Energy, bool Stress, bool Scaled, bool Plain>
  void pair_forces();
  template <Boundary B>
  void pair_forces_of();
  template <bool Energy>
  void gather_and_kick(bool kick);
  Vec2 branch(std::size_t p, std::int32_t i) const;
  // Calls mark(gap, smaller radius, state) on every listed pair; returns how many it marked.
  template <class Mark>
  std::int64_t mark_pairs(Mark mark);

  PairList pairs_;
  std::vector<ContactState> wall_state_;
  double drift_bound_ = 0;  // bound on any displacement since the last rebuild
  Mat2 href_ = Mat2::Identity();
  std::vector<double> funbal_;                   // |net force| before local damping
  std::vector<double> own_fx_, own_fy_, own_t_;  // force from the pairs where i is first
  std::vector<double> partial_;                  // per-block partial sums
  std::vector<std::int32_t> bin_;
  std::vector<WallGeom> wall_geom_;  // per-step scratch, reused
  std::vector<Vec2> wall_force_old_;
  double time_ = 0;
  std::int64_t steps_ = 0, rebuilds_ = 0, broken_bonds_ = 0;
  double initial_energy_ = 0;
  double rmin_ = 0;
  double force_dt_ = 0;  // time step of the current force evaluation (0 at prepare)
  Mat2 stress_ = Mat2::Zero();
  bool need_stress_ = false;
  bool rebuild_requested_ = false;
  bool fuse_next_ = false;  // the current force pass also does the next step's drift
  bool drifted_ = false;    // ... and it has: the next step starts after its drift
  DriftSums drift_sums_;
  bool prepared_ = false;
  EnergyLedger ledger_;  // integrals (work, dissipation) only
};

// particles per reduction block (fixed: determinism)

}  // namespace fdem::dem
