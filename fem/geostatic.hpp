#pragma once
// Geostatic start of an explicit run (docs/theory.md §3, eq. 3.36): the static equilibrium
// under gravity (and the other loads at t = 0) is solved by Newton-Raphson with the
// supports of the static problem; the explicit run starts from that state at rest, so it
// starts without a jolt. Supports that hold only the static problem (the far-field edges
// that become absorbing in the run) are released: their reactions become constant nodal
// forces of the run, so the released state is still in equilibrium.
#include <span>
#include <string>
#include <vector>

#include "fem/explicit_solver.hpp"
#include "fem/loads.hpp"
#include "fem/model.hpp"

namespace fdem::fem {

struct GeostaticState {
  std::vector<double> u;              // static displacement, all dofs
  std::vector<double> reaction;       // support force on the body, all dofs (0 where free)
  std::vector<MaterialState> states;  // per Gauss point
  int steps = 0, iterations = 0;      // Newton load steps and linear solves
  double residual = 0;                // relative residual of the last step
};

// Solves the static problem: gravity (and the loads) ramped over `steps` load steps (one
// suffices for a linear elastic model). Absorbing edges and ground motions play no part.
// Throws RunError if Newton fails (a slope that cannot stand under its own weight).
GeostaticState solve_geostatic(const FeModel& model, const Loads& static_loads, int steps = 1);

// The reactions of the dofs held in the static problem but free in the run, as a constant
// nodal force to add to the run's loads.
NodalForce released_reactions(const GeostaticState& g, const AssembledLoads& static_loads,
                              const AssembledLoads& run_loads);

// Puts the geostatic state into an explicit solver before its first step (displacement,
// and the material states unless the fast elastic kernel takes f = K u).
void start_from_geostatic(const GeostaticState& g, ExplicitSolver& fe);

}  // namespace fdem::fem
