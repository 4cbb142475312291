#pragma once
// An FE² run from its first output to its end (docs/theory.md §6, §10): the quasi-static
// Newton solver over a model whose material is an RveMaterial, with
//  - the output (fe2_output.hpp) at the start, every `every` steps and at the end;
//  - the pure-DEM reference (dem_reference.hpp) before the first step of a new run;
//  - settle events (fe2_settle.hpp) when Newton stalls, up to settle.max_events;
//  - checkpoint_<step>.h5 every checkpoint_every steps, and checkpoint_last.h5 at the end
//    of a run with checkpoints, when it fails (the last converged state) or when it is
//    interrupted (core::interrupted);
//  - a restart's earlier output kept (fe2_restart.hpp);
//  - under mpirun with several ranks, the RVEs spread over them (fe2_distribution.hpp),
//    rank 0 writing the output and the checkpoints, every rank stopping together.
#include <chrono>
#include <string>
#include <vector>

#include "coupling/fe2/dem_reference.hpp"
#include "coupling/fe2/fe2_checkpoint.hpp"
#include "coupling/fe2/fe2_output.hpp"
#include "coupling/fe2/fe2_settle.hpp"

namespace fdem::fe2 {

struct Fe2RunOptions {
  std::string out_dir;    // run.h5, run.xmf, rve.h5 and the checkpoints
  std::string case_path;  // the case file and its text, stored in /meta
  std::string case_text;
  std::string restart;       // the checkpoint the run continues from (empty: a new run)
  std::string label;         // "[label]" of the lines on stderr
  bool progress = true;      // a line per step and the log messages
  int every = 1;             // field output every this many steps (and the last)
  int checkpoint_every = 0;  // checkpoint_<step>.h5 every this many steps (0: never)
  std::vector<RvePoint> rve_points;
  SettleOptions settle;
  DemReferenceOptions dem_reference;
  double balance_tolerance = 0.1;                 // over MPI ranks (fe2_distribution.hpp)
  std::chrono::steady_clock::time_point started;  // of the run's wall_time
};

// Runs `solver` (over a model whose RveMaterial `material` is attached, `newton` its
// options) from the state `from` (a restart's counters, or none) to its end. Returns 0
// when completed, 130 when interrupted; a failing run throws RunError naming the failed
// RVEs, after writing its last converged state.
int run_fe2(fem::NewtonSolver& solver, RveMaterial& material, const fem::NewtonOptions& newton,
            const CheckpointCounters& from, const Fe2RunOptions& options);

}  // namespace fdem::fe2
