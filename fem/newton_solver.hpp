#pragma once
// Quasi-static Newton-Raphson (docs/theory.md §3): R(u) = F_ext(t) - F_int(u) = 0 on the free
// dofs, sparse tangent (SimplicialLDLT if every material's tangent is symmetric, SparseLU
// otherwise), Dirichlet conditions by elimination, load stepping in pseudo-time t with
// automatic step cutting. Convergence needs both
//   ||R||  <= tol_residual     * max(||F_ext||, ||F_int||)   (F_int includes reactions)
//   ||du|| <= tol_displacement * ||u - u_converged||
// A load step whose load and prescribed displacements are those the converged state was
// solved for (a constant gravity, a held load) is accepted without iterating: its step
// displacement is zero, so the second criterion would measure round-off against round-off.
#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/loads.hpp"
#include "fem/model.hpp"
#include "fem/second_gradient.hpp"

namespace fdem::fem {

struct NewtonOptions {
  double t_end = 1;
  double dt = 0.1;       // first step
  double dt_min = 1e-6;  // below this the run fails
  double dt_max = 0;     // 0: = dt
  int max_iterations = 25;
  // Stagnation: a step whose relative residual has not fallen below 0.9 times its best
  // value for this many iterations is cut at once (0: off, iterate to max_iterations).
  // For materials whose response is noisy or jumps (FE² RVEs at a metastable state), the
  // residual then wanders instead of converging and the remaining iterations are wasted.
  int stagnation_iterations = 0;
  // Noise floor (0: off): an attempt that stagnates or runs out of iterations is accepted
  // instead of cut when its iterate's relative residual is at most this. For a response
  // made of discrete events (FE² RVEs whose bonds break: the stress of a point jumps, and
  // nearby strains relax to different states), the residual has a floor that no step size
  // removes; the total-form residual of the next step then starts from what is left, so
  // the error is corrected, not accumulated. Accepted steps are reported (stalled).
  double accept_residual = 0;
  double tol_residual = 1e-8;
  double tol_displacement = 1e-8;
  int easy_iterations = 4;  // a step converged in <= this many iterations lets dt grow
  double growth = 1.5;
  // Predictor of a step: "tangent" (K(u_n) du = R with the prescribed increments, the
  // default) or, when a previous step exists, "extrapolate": the free dofs continue the
  // last accepted increment scaled by dt / dt_prev (a secant predictor; for a material
  // whose every update is costly, such as the FE² RVEs, it often meets the tolerance at
  // the first evaluation).
  bool extrapolate_predictor = false;
  // Indirect displacement control (Batoz & Dhatt 1979), for loads that pass a limit point:
  // from t = control_from on, a step prescribes the increment of q = c . u (c =
  // control_weights, one per dof; e.g. the mean radial displacement of a boundary) and the
  // load level, the pseudo-time t of F_ext(t), is found with u. Each iteration solves
  // K a = R and K b = dF_ext/dt with one factorization and takes du = a + dt b with the dt
  // that keeps c . u on its target; t may decrease after a limit point. Prescribed
  // displacements must not change after control_from. Empty weights: load control. Below
  // control_from (a controlled load level may fall under it) the load continues linearly
  // with its slope just after control_from, not back along the earlier load path.
  std::vector<double> control_weights;
  double control_from = 0;
  double control_increment = 0;  // first dq; cut and grown like dt
  double control_min = 0;        // below this |dq| the run fails (0: |control_increment| 1e-4)
  double control_max = 0;        // largest |dq| (0: |control_increment|)
  double control_end = 0;  // finished once q passes this value (towards control_increment's sign)
};

struct NewtonStepReport {
  double t = 0, dt = 0;
  // Linear solves of the accepted step (predictor included); 0: the load had not changed,
  // the converged state was accepted as it was.
  int iterations = 0;
  int cuts = 0;                         // step cuts before acceptance
  double residual = 0, correction = 0;  // relative values of the accepted iterate
  bool stalled = false;  // accepted at the noise floor (NewtonOptions::accept_residual)
};

// The converged state of a solver at pseudo-time t, as saved for a restart (FE²
// checkpoints) and restored: displacement, internal force (reactions on the prescribed
// dofs), material states, the size of the next step and the last accepted increment
// (extrapolate_predictor; du_prev empty: none).
struct NewtonState {
  double t = 0;
  double next_dt = 0;
  std::vector<double> u, f_int;
  std::vector<MaterialState> states;
  std::vector<double> du_prev;
  double dt_prev = 0;
};

class NewtonSolver {
 public:
  // second_gradient (optional, kept by the caller): the mixed second-gradient model of
  // docs/theory.md §3 "Second-gradient regularization"; the solver's unknowns are then u, psi and
  // lambda.
  NewtonSolver(const FeModel& model, const Loads& loads, NewtonOptions options,
               const SecondGradient* second_gradient = nullptr);
  ~NewtonSolver();
  NewtonSolver(const NewtonSolver&) = delete;
  NewtonSolver& operator=(const NewtonSolver&) = delete;

  bool finished() const;
  // Displacement control (NewtonOptions::control_weights): whether the steps are
  // controlled from the current state on, and the controlled quantity c . u.
  bool controlled() const;
  double control_value() const;
  // Advances one accepted step (cutting as needed). Throws RunError if the step would
  // have to become smaller than dt_min; the last converged state stays available.
  NewtonStepReport step();
  // Solves until t_end; calls on_step after each accepted step.
  void run(const std::function<void(const NewtonStepReport&)>& on_step = {});

  double time() const { return t_; }
  std::span<const double> displacement() const {
    return std::span<const double>(u_).first(model_->n_dofs());
  }
  // All unknowns of the converged state: u, then psi and lambda of a second-gradient model.
  std::span<const double> unknowns() const { return u_; }
  const SecondGradient* second_gradient() const { return sg_; }
  // Internal force of the converged state: on prescribed dofs these are the reactions.
  std::span<const double> internal_force() const {
    return std::span<const double>(fint_conv_).first(model_->n_dofs());
  }
  std::span<const MaterialState> states() const { return conv_; }
  // Initial (e.g. geostatic) states; call before the first step.
  std::span<MaterialState> initial_states() { return conv_; }
  // Restart (FE² checkpoints): state() saves what restore() takes back.
  NewtonState state() const;
  void restore(const NewtonState& state);
  double next_dt() const { return dt_; }
  // Displacement control state for a restart: the next dq and the last accepted one.
  double next_dq() const { return dq_; }
  double previous_dq() const { return dq_prev_; }
  void restore_control(double next_dq, double dq_prev) {
    if (next_dq != 0) dq_ = next_dq;
    dq_prev_ = dq_prev;
  }
  std::span<const double> previous_increment() const { return du_prev_; }
  double previous_dt() const { return dt_prev_; }
  const FeModel& model() const { return *model_; }
  const AssembledLoads& loads() const { return loads_; }
  // Optional log of every iteration ("t=... it=... |R|=... |du|=...").
  std::function<void(const std::string&)> log;

  // Timings of the last iteration (benchmark): assembly (internal force + tangent) and
  // linear solve (factorization + substitution), s.
  double last_assembly_seconds() const { return t_asm_; }
  double last_solve_seconds() const { return t_solve_; }

 private:
  struct LinearSolver;
  struct Attempt;      // the working data of one try_step
  enum class Verdict;  // what judge() makes of an iterate
  // dq == 0: a load step of dt; otherwise a controlled step of dq (dt: its first guess).
  bool try_step(double dt, double dq, NewtonStepReport& rep);
  // The parts of an attempt: predictor, residual, acceptance, update (false: cut the step).
  bool load_unchanged(Attempt& a);
  bool predict(Attempt& a, double dt, double dq);
  bool residual(Attempt& a, bool with_tangent);
  bool exact_residual(Attempt& a);
  bool predicted() const;
  Verdict judge(Attempt& a, int it);
  Verdict stop(Attempt& a, const std::string& why);
  bool correct(Attempt& a, std::chrono::steady_clock::time_point t0);
  bool solve_linear(Attempt& a, const char* what);
  void load_direction(Attempt& a);
  double control_of(const Eigen::VectorXd& v) const;
  // F_ext at load level t; controlled (after control_from), extended linearly below it.
  void load_at(double t, bool control, std::vector<double>& f);

  void setup_dofs();
  int internal_force_of(std::span<const double> du, std::span<Mat3> tangents);

  const FeModel* model_;
  const SecondGradient* sg_ = nullptr;
  AssembledLoads loads_;
  int nd_ = 0, n_free_ = 0;                     // all unknowns, and the free ones
  std::vector<int> fidx_;                       // free index of every unknown (-1: prescribed)
  Eigen::SparseMatrix<double> sg_ff_, k_full_;  // K_sg on the free dofs; K + K_sg
  std::vector<double> x_work_;
  NewtonOptions opt_;
  double t_ = 0, dt_;
  double dq_ = 0, dq_prev_ = 0;  // displacement control: next and last accepted dq
  std::vector<double> u_, u_trial_, fint_, fint_conv_, fext_, dfext_;
  std::vector<double> du_prev_;  // last accepted increment (all dofs)
  double dt_prev_ = 0;           // its step (0: no step accepted yet)
  std::vector<double> control_base_,
      control_slope_;  // F_ext(control_from) and F_ext'(control_from+)
  std::vector<MaterialState> conv_, trial_;
  std::vector<Mat3> tangents_;
  ElementBuffer buf_;
  TangentAssembler tangent_;
  std::unique_ptr<LinearSolver> lin_;
  double t_asm_ = 0, t_solve_ = 0;
  bool tangent_on_demand_ = false;  // some material's tangent is asked for only when iterating
  bool expensive_ = false;          // some material's update is expensive (commit in parallel)
  bool solved_ = false;  // the converged state is a solution (a step or a restore made it)
};

}  // namespace fdem::fem
