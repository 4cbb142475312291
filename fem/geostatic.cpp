#include "fem/geostatic.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::fem {

GeostaticState solve_geostatic(const FeModel& model, const Loads& static_loads, int steps) {
  Loads l = static_loads;
  l.absorbing.clear();  // dashpots are an explicit-only boundary
  l.ground.clear();
  // Gravity follows the load factor t in [0, 1]: a plastic slope is loaded gradually.
  l.gravity_scale = TimeFunction::ramp(1.0, 1.0);
  NewtonOptions o;
  o.t_end = 1;
  o.dt = 1.0 / std::max(1, steps);
  o.dt_min = 1e-4;
  NewtonSolver ns(model, l, o);
  GeostaticState g;
  try {
    ns.run([&](const NewtonStepReport& r) {
      ++g.steps;
      g.iterations += r.iterations;
      g.residual = r.residual;
    });
  } catch (const RunError& e) {
    throw RunError(std::string("geostatic start: the static solve under gravity failed (") +
                   e.what() + "); the slope may not stand under its own weight");
  }
  g.u.assign(ns.displacement().begin(), ns.displacement().end());
  g.states.assign(ns.states().begin(), ns.states().end());
  // Reaction on a prescribed dof: F_int - F_ext (the support's force on the body).
  std::vector<double> fext(model.n_dofs(), 0.0);
  ns.loads().external_force(1.0, fext);
  g.reaction.assign(model.n_dofs(), 0.0);
  for (int d : ns.loads().prescribed_dofs()) g.reaction[d] = ns.internal_force()[d] - fext[d];
  return g;
}

NodalForce released_reactions(const GeostaticState& g, const AssembledLoads& static_loads,
                              const AssembledLoads& run_loads) {
  NodalForce f;
  const auto& fidx = run_loads.free_index();
  for (int d : static_loads.prescribed_dofs())
    if (fidx[d] >= 0) {
      f.dofs.push_back(d);
      f.values.push_back(g.reaction[d]);
    }
  return f;
}

void start_from_geostatic(const GeostaticState& g, ExplicitSolver& fe) {
  if (fe.model().all_linear_elastic() && fe.options().fast_elastic) {
    fe.set_displacement(g.u);  // the fast kernel: f_int = K u
    return;
  }
  fe.set_initial_state(g.u, g.states);
}

}  // namespace fdem::fem
