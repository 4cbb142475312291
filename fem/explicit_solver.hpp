#pragma once
// Explicit dynamics (docs/theory.md §3): central difference, i.e. Newmark with beta = 0,
// gamma = 1/2, in its leap-frog form with a lumped mass M:
//   v_{n+1/2} = v_{n-1/2} + dt a_n            (first step: v_{1/2} = v_0 + dt/2 a_0)
//   u_{n+1}   = u_n + dt v_{n+1/2}
//   a_{n+1}   = M^-1 (F_ext(t_{n+1}) - F_int(u_{n+1}) - C v_{n+1/2}),  C = alpha M + beta K_el
// Prescribed dofs take their velocity (or the velocity reaching their displacement).
// Energies (trapezoidal work integrals over the steps):
//   kinetic  K = 1/2 v_n^T M v_n over free dofs,  v_n = v_{n-1/2} + dt/2 a_n
//   internal W_int = sum du . (F_int_n + F_int_{n+1}) / 2   (strain energy if elastic)
//   damping  W_damp = sum du . (F_damp,n + F_damp,n+1) / 2
//   external W_ext = sum du . (F_ext,n + F_ext,n+1) / 2 + reaction work on prescribed dofs
//   absorbed W_abs = sum du . (F_abs,n + F_abs,n+1) / 2   (absorbing-boundary dashpots)
//   balance  W_ext - K - W_int - W_damp - W_abs (zero up to O(dt^2) for a consistent run)
// Absorbing dashpots (absorbing_boundary.hpp, Loads::absorbing) are lumped 2x2 blocks C_a
// on the boundary nodes, taken at the central velocity v_{n+1} = v_{n+1/2} + dt/2 a_{n+1}:
//   (m_a I + dt/2 C_a) a_{n+1} = F_a - C_a v_{n+1/2}   (one 2x2 solve per node)
// which does not lower the stable step (docs/theory.md §3, eq. 3.15-3.17).
// For a coupling the step splits into advance() (new positions) and accelerate() (forces
// at the new positions, including extra_force() written by the coupling in between).
#include <memory>
#include <span>
#include <vector>

#include "fem/absorbing_boundary.hpp"
#include "fem/assembly.hpp"
#include "fem/elastic_kernel.hpp"
#include "fem/loads.hpp"
#include "fem/model.hpp"

namespace fdem::fem {

struct ExplicitOptions {
  double dt = 0;              // 0: safety * critical step
  double safety = 0.9;        // used when dt = 0
  double rayleigh_alpha = 0;  // 1/s, mass-proportional
  double rayleigh_beta = 0;   // s, stiffness-proportional
  bool check_dt = true;       // refuse dt above the critical step (InputError)
  // Linear-elastic models: f_int = K u with the coloured fast kernel (elastic_kernel.hpp)
  // instead of material-state updates; stresses are computed only when states() is read.
  bool fast_elastic = true;
};

struct Energies {
  double kinetic = 0, internal = 0, external = 0, damping = 0;
  double absorbed = 0;  // work of the absorbing-boundary dashpots
  double balance() const { return external - kinetic - internal - damping - absorbed; }
};

class ExplicitSolver {
 public:
  ExplicitSolver(const FeModel& model, const Loads& loads, ExplicitOptions options);
  ExplicitSolver(const ExplicitSolver&) = delete;
  ExplicitSolver& operator=(const ExplicitSolver&) = delete;

  double dt() const { return dt_; }
  double critical_dt() const { return dt_crit_; }
  double time() const { return t_; }
  long long step_count() const { return steps_; }

  void step() {
    advance();
    accelerate();
  }
  void advance();     // velocity to n+1/2, displacement to n+1, time to t_{n+1}
  void accelerate();  // forces and accelerations at t_{n+1}, energies

  // Changes the time step before the first step (a coupling that knows a smaller limit);
  // refused (InputError) above the stable limit when options.check_dt, or once started.
  void set_time_step(double dt);
  // Initial velocity and displacement (before the first step).
  void set_velocity(std::span<const double> v);
  void set_displacement(std::span<const double> u);
  // Initial displacement and material states of any material (geostatic start): the
  // internal force comes from the states' stresses, not from K u (no fast kernel).
  void set_initial_state(std::span<const double> u, std::span<const MaterialState> states);
  const ExplicitOptions& options() const { return opt_; }
  // Adds dv to v_{n+1/2} and dt dv to u_{n+1}, between advance() and accelerate(): the
  // velocity correction of a constraint (docs/theory.md §5). dv must be 0 on prescribed dofs.
  void correct_velocity(std::span<const double> dv);
  std::span<const double> displacement() const { return u_; }
  std::span<const double> velocity_half() const { return vh_; }  // v_{n-1/2}
  std::vector<double> velocity() const;                          // v_n (estimate)
  std::span<const double> acceleration() const { return a_; }
  std::span<const double> internal_force() const { return fint_; }
  std::span<const double> external_force() const { return fext_; }
  std::span<const double> nodal_mass() const { return mass_; }
  std::span<double> extra_force() { return extra_; }  // added to F_ext at accelerate()
  std::span<const MaterialState> states() const;      // current stresses/strains per Gauss point
  bool uses_fast_kernel() const { return kernel_ != nullptr; }
  bool has_absorbing_boundary() const { return !dash_.nodes.empty(); }
  std::span<MaterialState> initial_states() { return conv_; }
  const Energies& energies() const { return en_; }
  const FeModel& model() const { return *model_; }
  const AssembledLoads& loads() const { return loads_; }
  // true if every displacement and velocity is finite (checked by the caller at outputs).
  bool finite() const;

 private:
  friend struct ExplicitCheckpointAccess;  // explicit_checkpoint.cpp: saves and restores it
  void forces(double t);
  // Accelerations (and dashpot forces, absorbed work) of the dashpot nodes [first, last)
  // with the dashpot at v_{n+1/2} + h a; returns the absorbed work of the step.
  double dashpot_nodes(std::size_t first, std::size_t last, double h);
  const FeModel* model_;
  AssembledLoads loads_;
  ExplicitOptions opt_;
  double dt_ = 0, dt_crit_ = 0, t_ = 0;
  long long steps_ = 0;
  bool started_ = false;
  std::vector<double> mass_, inv_mass_, mass_free_;  // per dof
  bool damped_ = false;
  std::vector<double> u_, vh_, a_, du_, fint_, fint_old_, fext_, fext_old_, fdamp_, fdamp_old_,
      extra_, kv_, react_old_, partial_;
  mutable std::vector<MaterialState> conv_, trial_;
  mutable ElementBuffer buf_;
  mutable bool states_stale_ = false;
  std::unique_ptr<ElasticForceKernel> kernel_;
  Energies en_;
  NodalDashpots dash_;
  std::vector<std::size_t> dash_block_;  // dashpot nodes of energy block b: [b], [b+1])
  std::vector<double> fdash_;            // dashpot force per dof (zero off the boundary)
};

}  // namespace fdem::fem
