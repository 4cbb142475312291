#pragma once
// The state of a static (quasi-static Newton, docs/theory.md §3) run between two load steps
// in a group of a checkpoint file (core/run_checkpoint.hpp), so that a restarted run takes
// the same steps with the same bits (NewtonSolver::state() and the displacement control):
//   <group>@{t, next_dt, dt_prev, next_dq, dq_prev, steps}
//   <group>/{u, f_int, du_prev} (n_dofs)
//   <group>/states, state_tags: the converged Gauss-point states (fem/material_state_io.hpp)
// `steps` is the run's count of accepted load steps (its output schedule). Doubles are
// stored exactly.
#include <string>

#include "fem/explicit_checkpoint.hpp"

namespace fdem::core {
class H5File;
}

namespace fdem::fem {

class NewtonSolver;

void write_newton_state(core::H5File& f, const std::string& group, const NewtonSolver& s,
                        long long steps);
// The dof and Gauss-point counts of a stored state (to check a restart before any work).
StoredExplicitSize stored_newton_size(const core::H5File& f, const std::string& group);
// Restores `s`, built from the same case, to the stored state; returns the step count.
long long read_newton_state(const core::H5File& f, const std::string& group, NewtonSolver& s);

}  // namespace fdem::fem
