#pragma once
// Checkpoint of the whole multiscale state (docs/theory.md §6): the converged FE state of the
// Newton solver and every Gauss point's converged RVE, in one HDF5 file (core::H5File):
//   /checkpoint                attributes: t, next_dt, step, n_points, dt_prev, format_version
//   /checkpoint/settle_events  (1) the run's settle events so far (its allowance is per run)
//   /checkpoint/u, /checkpoint/f_int, /checkpoint/du_prev    (n_dofs)
//   /checkpoint/control        (2) displacement control: next and previous load-level step
//   /checkpoint/states/{stress,strain,plastic_strain} (np,4), eq_plastic_strain (np),
//                      slot (np), regime (np)
//   /checkpoint/rve            the np RVE states (dem/dem_state_io.hpp: particle_offset,
//        particle_id, particle_data (N,13) with columns x y vx vy theta omega r m inv_m inv_I
//        fx fy t, history_offset, history_ids, history_{ut,theta_r,bonded,cohesive}, cell
//        (np,4)), a Gauss point of another owner without disks; and
//   /checkpoint/rve/broken_bonds (np), info (np,15)
//        columns tangent (9, row-major) coordination broken_fraction unbalanced inertia steps ok
//        (ok: 0 failed, 1 in equilibrium, 2 accepted by solve.accept_unbalanced)
// A checkpoint without format_version (written before it existed) has the same layout and
// is read as version 1; a dataset it lacks is an error that names the file and the dataset.
// Doubles are stored exactly, and the RVEs are rebuilt the way a commit rebuilds them, so
// a restarted run continues with the same bits as an uninterrupted one.
#include <string>

#include "coupling/fe2/rve_material.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::fe2 {

// The run's counters that a restart continues from.
struct CheckpointCounters {
  long long step = 0;
  int settle_events = 0;  // RveMaterial::settle events of the run (rve.settle.max_events)
};

// The info row of a Gauss point (/checkpoint/rve/info) and back: also the form in which
// infos travel between MPI ranks (rve_message.hpp).
inline constexpr int kCheckpointInfoColumns = 15;
void checkpoint_info_row(const RvePointInfo& in, double* row);
RvePointInfo checkpoint_point_info(const double* row);

void write_checkpoint(const std::string& path, const fem::NewtonSolver& solver,
                      const RveMaterial& material, const CheckpointCounters& counters);
// Restores the solver and the material (attached to the same model); returns the
// counters. `where` names the input in errors (a file that is not a checkpoint of this
// model).
CheckpointCounters read_checkpoint(const std::string& path, fem::NewtonSolver& solver,
                                   RveMaterial& material, const std::string& where);
// Checks, before any work and without reading the RVE states, that `path` is an FE²
// checkpoint a model of n_dofs degrees of freedom and n_points Gauss points can continue
// from: it opens as HDF5, /checkpoint has a format_version this fdem reads and every
// dataset and attribute read_checkpoint needs, of the model's sizes. Throws InputError
// naming `where` and the file (a truncated or corrupt file does not open).
void check_checkpoint(const std::string& path, std::size_t n_dofs, std::size_t n_points,
                      const std::string& where);

}  // namespace fdem::fe2
