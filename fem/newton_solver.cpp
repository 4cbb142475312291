// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics for the Eigen
// kernels instantiated here: the intrinsics start from undefined vectors on purpose (GCC bug
// 105593). Reading the intrinsics header first, with that warning off, silences these false
// positives and nothing else (the warning points into that header).
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "core/error.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::fem {

struct NewtonSolver::LinearSolver {
  bool symmetric = true;
  bool analyzed = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  bool solve(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    if (symmetric) {
      if (!analyzed) {
        ldlt.analyzePattern(K);
        analyzed = true;
      }
      ldlt.factorize(K);
      if (ldlt.info() != Eigen::Success) return false;
      x = ldlt.solve(b);
    } else {
      if (!analyzed) {
        lu.analyzePattern(K);
        analyzed = true;
      }
      lu.factorize(K);
      if (lu.info() != Eigen::Success) return false;
      x = lu.solve(b);
    }
    return x.allFinite();
  }
  // Another right-hand side with the last factorization, in place.
  bool resolve(Eigen::VectorXd& v) {
    v = symmetric ? Eigen::VectorXd(ldlt.solve(v)) : Eigen::VectorXd(lu.solve(v));
    return v.allFinite();
  }
};

NewtonSolver::NewtonSolver(const FeModel& model, const Loads& loads, NewtonOptions options,
                           const SecondGradient* second_gradient)
    : model_(&model),
      sg_(second_gradient),
      loads_(model, loads),
      opt_(options),
      dt_(options.dt),
      tangent_(model, loads_.free_index()),
      lin_(std::make_unique<LinearSolver>()) {
  setup_dofs();
  if (!loads.absorbing.empty())
    throw InputError(
        "absorbing boundaries act on the velocity: explicit dynamics only, not the "
        "quasi-static Newton solver");
  if (opt_.dt_max <= 0) opt_.dt_max = opt_.dt;
  const int nd = nd_;
  u_.assign(nd, 0.0);
  u_trial_ = fint_ = fint_conv_ = fext_ = dfext_ = du_prev_ = x_work_ = u_;
  conv_.assign(model.n_points(), MaterialState{});
  trial_ = conv_;
  tangents_.assign(model.n_points(), Mat3::Zero());
  if (!opt_.control_weights.empty()) {
    if (static_cast<int>(opt_.control_weights.size()) != model.n_dofs())
      throw InputError("displacement control: " + std::to_string(opt_.control_weights.size()) +
                       " weights for " + std::to_string(model.n_dofs()) + " dofs");
    if (!(opt_.control_increment != 0))
      throw InputError("displacement control: the increment must not be 0");
    if (opt_.control_max <= 0) opt_.control_max = std::abs(opt_.control_increment);
    if (opt_.control_min <= 0) opt_.control_min = 1e-4 * std::abs(opt_.control_increment);
    // The load level is an unknown of a controlled step: a prescribed displacement that
    // moved with it would need its own derivative, which the update below leaves out.
    const auto& pd = loads_.prescribed_dofs();
    for (std::size_t i = 0; i < pd.size(); ++i)
      for (double t : {0.5 * (opt_.control_from + opt_.t_end), opt_.t_end})
        if (loads_.displacement(i, t) != loads_.displacement(i, opt_.control_from))
          throw InputError("displacement control: the prescribed displacement of dof " +
                           std::to_string(pd[i]) +
                           " changes after control_from (t = " + std::to_string(opt_.control_from) +
                           "); only constant ones are allowed there");
    dq_ = opt_.control_increment;
  }
  for (const auto& m : model.materials())
    lin_->symmetric = lin_->symmetric && m->symmetric_tangent();
  // The enlarged system of the mixed element is a saddle point (zero lambda block): LU.
  if (sg_) lin_->symmetric = false;
  for (const CostlyMaterial* m : model.costly_materials())
    tangent_on_demand_ = tangent_on_demand_ || m->tangent_on_demand();
  expensive_ = !model.costly_materials().empty();
}

NewtonSolver::~NewtonSolver() = default;

// The dofs of the solver: the displacements, then (second-gradient model) psi and lambda,
// all free (docs/theory.md §3 "Second-gradient regularization": natural conditions on psi, no
// double forces).
void NewtonSolver::setup_dofs() {
  const int nb = model_->n_dofs();
  nd_ = nb;
  fidx_ = loads_.free_index();
  n_free_ = loads_.n_free();
  if (!sg_) return;
  if (sg_->n_base() != nb)
    throw InputError("second-gradient model: built for another model (" +
                     std::to_string(sg_->n_base()) + " displacement dofs, " + std::to_string(nb) +
                     " here)");
  nd_ = sg_->n_total();
  fidx_.resize(nd_);
  for (int d = nb; d < nd_; ++d) fidx_[d] = n_free_++;
  // K_sg on the free dofs (eq. 3.26): fixed; added to the material tangent at each solve.
  std::vector<Eigen::Triplet<double>> t;
  const auto& K = sg_->matrix();
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
      if (fidx_[it.row()] >= 0 && fidx_[col] >= 0)
        t.emplace_back(fidx_[it.row()], fidx_[col], it.value());
  sg_ff_.resize(n_free_, n_free_);
  sg_ff_.setFromTriplets(t.begin(), t.end());
}

// The internal force of the iterate u_n + du (every dof), with the Gauss-point tangents if
// asked for: the material's on u, plus K_sg x of the second-gradient part (eq. 3.26).
int NewtonSolver::internal_force_of(std::span<const double> du, std::span<Mat3> tangents) {
  const int failed = fem::internal_force(*model_, du, conv_, trial_, fint_, buf_, tangents);
  if (sg_) {
    std::fill(fint_.begin() + model_->n_dofs(), fint_.end(), 0.0);
    for (int d = 0; d < nd_; ++d) x_work_[d] = u_[d] + du[d];
    sg_->add_force(x_work_, fint_);
  }
  return failed;
}

bool NewtonSolver::controlled() const {
  // Once a controlled step is accepted (dq_prev_ != 0) control stays on, also when the load
  // level has fallen below control_from.
  return !opt_.control_weights.empty() && (t_ >= opt_.control_from * (1 - 1e-12) || dq_prev_ != 0);
}

namespace {
// Step of the one-sided derivative dF_ext/dt of the piecewise-linear load tables.
double load_derivative_step(double t_end) { return 1e-6 * std::max(1.0, t_end); }

// c . u over all dofs.
double weighted_sum(const std::vector<double>& c, std::span<const double> u) {
  double q = 0;
  for (std::size_t d = 0; d < c.size(); ++d) q += c[d] * u[d];
  return q;
}
}  // namespace

double NewtonSolver::control_value() const { return weighted_sum(opt_.control_weights, u_); }

bool NewtonSolver::finished() const {
  if (t_ >= opt_.t_end * (1 - 1e-12)) return true;
  if (!controlled()) return false;
  // As for t_end, a round-off short of control_end counts as reached: q is a sum of
  // increments (and c . u a sum over the dofs), which lands on control_end only to the last
  // bits, and on either side of it depending on the rounding (FMA contraction or not);
  // stopping only once q >= control_end would add a whole extra increment past control_end
  // whenever q lands 1e-18 short of it.
  const double slack =
      1e-12 * std::max(std::abs(opt_.control_end), std::abs(opt_.control_increment));
  return (control_value() - opt_.control_end) * std::copysign(1.0, opt_.control_increment) >=
         -slack;
}

void NewtonSolver::load_at(double t, bool control, std::vector<double>& f) {
  if (!control || t >= opt_.control_from) {
    loads_.external_force(t, f);
    return;
  }
  // A controlled load level below control_from (after a limit point): the load continues
  // along the direction it has just after control_from, F(t) = F(from) + (t - from) F'(from+),
  // instead of going back along the load path that led to control_from (e.g. re-applying a
  // pressure that an earlier stage removed).
  if (control_base_.empty()) {
    const double h = load_derivative_step(opt_.t_end);
    control_base_.resize(f.size());
    control_slope_.resize(f.size());
    loads_.external_force(opt_.control_from, control_base_);
    loads_.external_force(opt_.control_from + h, control_slope_);
    for (std::size_t d = 0; d < f.size(); ++d)
      control_slope_[d] = (control_slope_[d] - control_base_[d]) / h;
  }
  for (std::size_t d = 0; d < f.size(); ++d)
    f[d] = control_base_[d] + (t - opt_.control_from) * control_slope_[d];
}

// The working data of one attempt at a step, shared by its parts: predictor, residual,
// acceptance, update.
struct NewtonSolver::Attempt {
  Attempt(int nd, int nf, bool control)
      : control(control), du(nd, 0.0), w(nd, 0.0), g(nd, 0.0), R(nf), x(nf), b(nf) {}
  bool control;                // a controlled step: the load level is found with u
  double t_new = 0;            // the load level of the iterate
  double q_target = 0;         // controlled: c . u at the end of the step
  std::vector<double> du;      // iterate - converged state (all dofs)
  std::vector<double> w, g;    // increments of the prescribed dofs, and K w
  Eigen::VectorXd R, x, b;     // residual and correction (free dofs); controlled: K^-1 dF_ext/dt
  double rn = 0, res_rel = 0;  // |R| and |R| / max(|F_ext|, |F_int|)
  double corr_rel = 1;         // |correction| / |u - u_converged| of the last correction
  double best = std::numeric_limits<double>::infinity();
  int since_best = 0;  // iterations since the residual last fell below 0.9 best
};

enum class NewtonSolver::Verdict { Iterate, Converged, Stalled, Cut };

bool NewtonSolver::try_step(double dt, double dq, NewtonStepReport& rep) {
  using Clock = std::chrono::steady_clock;
  const int nd = nd_;
  Attempt a(nd, n_free_, dq != 0);
  a.t_new = t_ + dt;
  load_at(a.t_new, a.control, fext_);
  a.q_target = a.control ? control_value() + dq : 0.0;
  if (!a.control && load_unchanged(a)) {
    rep.t = a.t_new;
    rep.iterations = 0;
    rep.residual = a.res_rel;
    rep.correction = 0;
    rep.stalled = false;
    return true;
  }
  for (const CostlyMaterial* mat : model_->costly_materials()) mat->begin_attempt();
  if (!predict(a, dt, dq)) return false;
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    const auto t0 = Clock::now();
    for (int d = 0; d < nd; ++d) a.du[d] = u_trial_[d] - u_[d];
    // With a tangent on demand the residual is checked first: a converged iterate needs none.
    if (!residual(a, !tangent_on_demand_)) return false;
    if (log) {
      std::ostringstream s;
      s << "t=" << a.t_new << " it=" << it << " |R|/ref=" << a.res_rel
        << " |du|/|u_step|=" << a.corr_rel;
      log(s.str());
    }
    const Verdict v = judge(a, it);
    if (v == Verdict::Cut) return false;
    if (v != Verdict::Iterate) {
      rep.t = a.t_new;
      rep.iterations = it;
      rep.residual = a.res_rel;
      rep.correction = a.corr_rel;
      rep.stalled = v == Verdict::Stalled;
      return true;
    }
    if (!correct(a, t0)) return false;
  }
  return false;  // not reached: the last iteration accepts or cuts
}

// A load step whose problem is the one the converged state has solved: no prescribed
// displacement moves and the external force is the same, bit for bit (a constant gravity,
// a held load). The converged state is its solution, and the step is accepted as it is:
// Newton would only correct round-off, and the correction criterion would divide that
// round-off by a step displacement of round-off (|du|/|u_step| near 1, never converging,
// the step cut down to dt_min). Then u_trial = u_n and nothing is committed (try_step
// reports 0 iterations). Only once the converged state is a solution (a step or a restore
// made it; initial states are not) and outside displacement control.
bool NewtonSolver::load_unchanged(Attempt& a) {
  if (!solved_ || controlled()) return false;
  const auto& pd = loads_.prescribed_dofs();
  for (std::size_t i = 0; i < pd.size(); ++i)
    if (loads_.displacement(i, a.t_new) != u_[pd[i]]) return false;
  std::vector<double> f_conv(fext_.size());
  loads_.external_force(t_, f_conv);
  if (f_conv != fext_) return false;
  // The residual of the converged state, for the report.
  const auto& fidx = fidx_;
  double r2 = 0, fe = 0, fi = 0;
  for (int d = 0; d < nd_; ++d) {
    fi += fint_conv_[d] * fint_conv_[d];
    if (fidx[d] >= 0) {
      const double r = fext_[d] - fint_conv_[d];
      r2 += r * r;
      fe += fext_[d] * fext_[d];
    }
  }
  a.rn = std::sqrt(r2);
  a.res_rel = a.rn / std::max({std::sqrt(fe), std::sqrt(fi), 1e-300});
  u_trial_ = u_;
  fint_ = fint_conv_;
  if (log) {
    std::ostringstream s;
    s << "t=" << a.t_new << ": the load has not changed since t=" << t_
      << "; the converged state is accepted as it is (|R|/ref=" << a.res_rel << ")";
    log(s.str());
  }
  return true;
}

// Controlled steps: the load direction dF_ext/dt at the iterate's load level (one-sided:
// the tables are piecewise linear, and a step moves forward in t before a limit point).
void NewtonSolver::load_direction(Attempt& a) {
  const auto& fidx = fidx_;
  const double h = load_derivative_step(opt_.t_end);
  load_at(a.t_new + h, a.control, dfext_);
  for (int d = 0; d < nd_; ++d)
    if (fidx[d] >= 0) a.b[fidx[d]] = (dfext_[d] - fext_[d]) / h;
}

// c . u of the iterate plus c . (v on the free dofs).
double NewtonSolver::control_of(const Eigen::VectorXd& v) const {
  const auto& fidx = fidx_;
  const std::vector<double>& c = opt_.control_weights;  // on the displacement dofs only
  double q = 0;
  for (int d = 0; d < static_cast<int>(c.size()); ++d)
    if (c[d] != 0) q += c[d] * (fidx[d] >= 0 ? v[fidx[d]] : 0.0);
  return q;
}

// K x = R with the tangents of the last update (controlled: and K b = dF_ext/dt with the
// same factorization); false: the factorization failed.
bool NewtonSolver::solve_linear(Attempt& a, const char* what) {
  using Clock = std::chrono::steady_clock;
  const auto t1 = Clock::now();
  tangent_.assemble(tangents_);
  if (sg_) {
    // The material tangent (displacement rows first) plus K_sg (eq. 3.26).
    Eigen::SparseMatrix<double> Ku = tangent_.matrix();
    Ku.conservativeResize(n_free_, n_free_);
    k_full_ = Ku + sg_ff_;
  }
  const auto t2 = Clock::now();
  bool ok = lin_->solve(sg_ ? k_full_ : tangent_.matrix(), a.R, a.x);
  if (ok && a.control) {
    // The load direction with the same factorization: b <- K^-1 dF_ext/dt.
    load_direction(a);
    ok = lin_->resolve(a.b);
  }
  const auto t3 = Clock::now();
  t_asm_ += std::chrono::duration<double>(t2 - t1).count();
  t_solve_ = std::chrono::duration<double>(t3 - t2).count();
  if (!ok && log)
    log("t=" + std::to_string(a.t_new) + ": tangent factorization failed (" + what +
        "); cutting the step");
  return ok;
}

// Predictor (iteration 0) from the converged state: K_ff dx = F_ext - F_int(u_n) - K_fc dU_c
// with dU_c the increment of the prescribed dofs and K the tangent at u_n. Putting dU_c
// into the material first would strain only the first layer of elements and make the
// first iterate far off in plastic problems.
bool NewtonSolver::predict(Attempt& a, double dt, double dq) {
  using Clock = std::chrono::steady_clock;
  const FeModel& m = *model_;
  const auto& fidx = fidx_;
  const int nd = nd_;
  const auto& pd = loads_.prescribed_dofs();
  for (std::size_t i = 0; i < pd.size(); ++i)
    a.w[pd[i]] = loads_.displacement(i, a.t_new) - u_[pd[i]];
  if (a.control && opt_.extrapolate_predictor && dq_prev_ != 0) {
    // The last controlled increment, load level included, scaled to dq.
    const double f = dq / dq_prev_;
    a.t_new = t_ + f * dt_prev_;
    u_trial_ = u_;
    for (int d = 0; d < nd; ++d) u_trial_[d] += fidx[d] >= 0 ? f * du_prev_[d] : a.w[d];
  } else if (a.control) {
    // Tangent predictor along the load direction: K b = dF_ext/dt at u_n, dt = dq / (c . b);
    // the residual of the converged state (R) is corrected in the first iteration.
    if (internal_force_of(a.du, tangents_)) return false;
    a.R.setZero();
    if (!solve_linear(a, "predictor")) return false;
    const double cb = control_of(a.b);
    if (!(std::abs(cb) > 0)) {
      if (log)
        log("t=" + std::to_string(t_) +
            ": the load does not move the controlled displacement; cutting the step");
      return false;
    }
    const double dtl = dq / cb;
    a.t_new = t_ + dtl;
    u_trial_ = u_;
    for (int d = 0; d < nd; ++d)
      if (fidx[d] >= 0) u_trial_[d] += dtl * a.b[fidx[d]];
  } else if (opt_.extrapolate_predictor && dt_prev_ > 0) {
    const double f = dt / dt_prev_;
    u_trial_ = u_;
    for (int d = 0; d < nd; ++d) u_trial_[d] += fidx[d] >= 0 ? f * du_prev_[d] : a.w[d];
  } else {
    const auto t0 = Clock::now();
    if (internal_force_of(a.du, tangents_)) return false;
    elastic_force(m, a.w, a.g, buf_, tangents_);
    if (sg_) {
      std::fill(a.g.begin() + m.n_dofs(), a.g.end(), 0.0);
      sg_->add_force(a.w, a.g);
    }
    for (int d = 0; d < nd; ++d)
      if (fidx[d] >= 0) a.R[fidx[d]] = fext_[d] - fint_[d] - a.g[d];
    t_asm_ = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!solve_linear(a, "predictor")) return false;
    u_trial_ = u_;
    for (int d = 0; d < nd; ++d) {
      u_trial_[d] += a.w[d];
      if (fidx[d] >= 0) u_trial_[d] += a.x[fidx[d]];
    }
  }
  return true;
}

// Internal force and residual of the iterate (R on the free dofs); false: some material
// point failed or the residual is not finite.
bool NewtonSolver::residual(Attempt& a, bool with_tangent) {
  const auto& fidx = fidx_;
  if (a.control) load_at(a.t_new, true, fext_);  // the load level moves with the iterate
  const int failed =
      internal_force_of(a.du, with_tangent ? std::span<Mat3>(tangents_) : std::span<Mat3>{});
  if (failed) {
    if (log)
      log("t=" + std::to_string(a.t_new) + ": " + std::to_string(failed) +
          " material points failed; cutting the step");
    return false;
  }
  double r2 = 0, fe = 0, fi = 0;
  for (int d = 0; d < nd_; ++d) {
    fi += fint_[d] * fint_[d];
    if (fidx[d] >= 0) {
      const double r = fext_[d] - fint_[d];
      a.R[fidx[d]] = r;
      r2 += r * r;
      fe += fext_[d] * fext_[d];
    }
  }
  a.rn = std::sqrt(r2);
  a.res_rel = a.rn / std::max({std::sqrt(fe), std::sqrt(fi), 1e-300});
  return std::isfinite(a.rn);
}

bool NewtonSolver::predicted() const {
  for (const CostlyMaterial* mat : model_->costly_materials())
    if (mat->predicted()) return true;
  return false;
}

// The residual of the same iterate with every point computed for real (no predictions).
bool NewtonSolver::exact_residual(Attempt& a) {
  for (const CostlyMaterial* mat : model_->costly_materials()) mat->set_exact(true);
  const bool ok = residual(a, !tangent_on_demand_);
  for (const CostlyMaterial* mat : model_->costly_materials()) mat->set_exact(false);
  return ok;
}

// Acceptance of iterate `it`: converged (confirmed without predictions), or out of
// iterations or stagnating (then accepted at the noise floor or cut), or go on iterating.
NewtonSolver::Verdict NewtonSolver::judge(Attempt& a, int it) {
  auto converged = [&] {
    return (a.res_rel <= opt_.tol_residual || a.rn == 0) && a.corr_rel <= opt_.tol_displacement;
  };
  if (converged() && predicted()) {
    // Confirmation: the same iterate with every point computed for real.
    if (!exact_residual(a)) return Verdict::Cut;
    if (log) {
      std::ostringstream s;
      s << "t=" << a.t_new << " it=" << it
        << " confirmed without predictions: |R|/ref=" << a.res_rel;
      log(s.str());
    }
  }
  if (converged()) return Verdict::Converged;
  if (it == opt_.max_iterations)
    return stop(a, "no convergence in " + std::to_string(opt_.max_iterations) + " iterations");
  if (a.res_rel < 0.9 * a.best) {
    a.best = a.res_rel;
    a.since_best = 0;
  } else if (opt_.stagnation_iterations > 0 && ++a.since_best >= opt_.stagnation_iterations) {
    std::ostringstream s;
    s << "residual stagnates (best " << a.best << " in the last " << opt_.stagnation_iterations
      << " iterations)";
    return stop(a, s.str());
  }
  return Verdict::Iterate;
}

// Out of iterations or stagnating: accepted at the noise floor, or cut.
NewtonSolver::Verdict NewtonSolver::stop(Attempt& a, const std::string& why) {
  if (a.res_rel <= opt_.accept_residual && predicted() && !exact_residual(a)) return Verdict::Cut;
  if (a.res_rel <= opt_.accept_residual) {
    if (log) {
      std::ostringstream s;
      s << "t=" << a.t_new << ": " << why << "; accepted at the noise floor (|R|/ref=" << a.res_rel
        << " <= accept_residual=" << opt_.accept_residual << ")";
      log(s.str());
    }
    return Verdict::Stalled;
  }
  if (log) log("t=" + std::to_string(a.t_new) + ": " + why + "; cutting the step");
  return Verdict::Cut;
}

// The Newton update of the iterate: the tangent (if it is asked for only now), K x = R,
// the load level of a controlled step, and the relative size of the correction. t0: start
// of the iteration (assembly timing).
bool NewtonSolver::correct(Attempt& a, std::chrono::steady_clock::time_point t0) {
  const auto& fidx = fidx_;
  const int nd = nd_;
  if (tangent_on_demand_) {
    const int failed_tangent = internal_force_of(a.du, tangents_);
    if (failed_tangent) {
      if (log)
        log("t=" + std::to_string(a.t_new) + ": " + std::to_string(failed_tangent) +
            " material points failed in the tangent; cutting the step");
      return false;
    }
  }
  t_asm_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!solve_linear(a, "iteration")) return false;
  if (a.control) {
    // du = a + dtl b with c . (u + du) = q_target (Batoz-Dhatt).
    const double cb = control_of(a.b);
    if (!(std::abs(cb) > 0)) return false;
    const double dtl =
        (a.q_target - weighted_sum(opt_.control_weights, u_trial_) - control_of(a.x)) / cb;
    a.x += dtl * a.b;
    a.t_new += dtl;
  }
  double xn = 0, dn = 0;
  for (int d = 0; d < nd; ++d)
    if (fidx[d] >= 0) {
      u_trial_[d] += a.x[fidx[d]];
      xn += a.x[fidx[d]] * a.x[fidx[d]];
    }
  for (int d = 0; d < nd; ++d) dn += (u_trial_[d] - u_[d]) * (u_trial_[d] - u_[d]);
  a.corr_rel = dn > 0 ? std::sqrt(xn / dn) : (xn > 0 ? 1.0 : 0.0);
  return true;
}

NewtonStepReport NewtonSolver::step() {
  NewtonStepReport rep;
  const bool controlled_run = controlled();
  // A controlled run ends at the load level t_end: once a controlled step would pass it
  // (predicted from the last controlled increment, or found so), the last step is a load
  // step to t_end (past t_end the tables are constant, F' = 0, and the bordered system of
  // a controlled iterate is singular).
  bool passed_end = false, end_failed = false;
  while (true) {
    const bool to_end = controlled_run && !end_failed &&
                        (passed_end || (dq_prev_ != 0 && t_ + dq_ / dq_prev_ * dt_prev_ >=
                                                             opt_.t_end * (1 - 1e-12)));
    const bool control = controlled_run && !to_end;
    double dt = to_end ? opt_.t_end - t_ : std::min(dt_, opt_.t_end - t_);
    // Load control stops exactly at control_from.
    if (!opt_.control_weights.empty() && !controlled_run) dt = std::min(dt, opt_.control_from - t_);
    const double dq = control ? dq_ : 0.0;
    bool ok = try_step(dt, dq, rep);
    if (ok && control && rep.t > opt_.t_end * (1 + 1e-12)) {
      ok = false;
      if (!end_failed) {
        passed_end = true;  // converged past t_end (not predicted): redo as the load step to it
        continue;
      }
    }
    if (ok) {
      // A controlled step found its own load increment; a load step keeps dt exactly
      // (t_ + dt - t_ may differ from dt in the last bit, and the extrapolating predictor
      // scales by dt / dt_prev).
      if (control) dt = rep.t - t_;
      const FeModel& m = *model_;
      // A commit touches only its own point; an expensive material's commit is costly
      // (FE²: an RVE rebuilt from its snapshot): in parallel.
      const int np = m.n_points();
      // A step accepted without iterating (load_unchanged) has nothing to commit.
      if (rep.iterations > 0) {
#pragma omp parallel for schedule(dynamic, 1) if (expensive_)
        for (int k = 0; k < np; ++k) m.material(m.point_element(k)).commit(trial_[k], conv_[k]);
      }
      for (int d = 0; d < nd_; ++d) du_prev_[d] = u_trial_[d] - u_[d];
      dt_prev_ = dt;
      dq_prev_ = to_end ? weighted_sum(opt_.control_weights, u_trial_) - control_value() : dq;
      u_ = u_trial_;
      fint_conv_ = fint_;
      solved_ = true;
      t_ = control ? rep.t : t_ + dt;
      rep.t = t_;
      rep.dt = dt;
      if (rep.iterations <= opt_.easy_iterations) {
        if (control)
          dq_ = std::copysign(std::min(std::abs(dq_) * opt_.growth, opt_.control_max), dq_);
        else
          dt_ = std::min(dt_ * opt_.growth, opt_.dt_max);
      }
      return rep;
    }
    ++rep.cuts;
    if (controlled_run) {
      // After a failed load step to t_end, halved controlled steps (a limit load just
      // below t_end is passed under control).
      if (to_end) end_failed = true;
      dq_ = 0.5 * dq_;
      if (std::abs(dq_) < opt_.control_min) {
        std::ostringstream s;
        s << "quasi-static Newton (displacement control): no convergence from t=" << t_
          << ", controlled value " << control_value() << "; the increment was cut " << rep.cuts
          << " times down to " << dq_ << ", below control_min=" << opt_.control_min
          << " (output up to t=" << t_ << " is valid)";
        throw RunError(s.str());
      }
      continue;
    }
    dt_ = 0.5 * dt;
    if (dt_ < opt_.dt_min) {
      std::ostringstream s;
      s << "quasi-static Newton: no convergence from t=" << t_ << "; the load step was cut "
        << rep.cuts << " times down to " << dt_ << ", below dt_min=" << opt_.dt_min
        << " (the structure may have reached its limit load; output up to t=" << t_ << " is valid)";
      throw RunError(s.str());
    }
  }
}

NewtonState NewtonSolver::state() const {
  NewtonState s;
  s.t = t_;
  s.next_dt = dt_;
  s.u = u_;
  s.f_int = fint_conv_;
  s.states = conv_;
  s.du_prev = du_prev_;
  s.dt_prev = dt_prev_;
  return s;
}

void NewtonSolver::restore(const NewtonState& s) {
  if (s.u.size() != u_.size() || s.f_int.size() != fint_conv_.size() ||
      s.states.size() != conv_.size())
    throw InputError("Newton restart: the saved state does not match the model (" +
                     std::to_string(s.u.size() / 2) + " nodes, " + std::to_string(s.states.size()) +
                     " Gauss points saved)");
  if (!s.du_prev.empty() && s.du_prev.size() != u_.size())
    throw InputError("Newton restart: the saved previous increment does not match the model");
  t_ = s.t;
  dt_ = s.next_dt;
  u_ = s.u;
  fint_conv_ = s.f_int;
  conv_ = s.states;
  trial_ = conv_;
  if (s.du_prev.empty())
    std::fill(du_prev_.begin(), du_prev_.end(), 0.0);
  else
    du_prev_ = s.du_prev;
  dt_prev_ = s.du_prev.empty() ? 0.0 : s.dt_prev;
  solved_ = true;
}

void NewtonSolver::run(const std::function<void(const NewtonStepReport&)>& on_step) {
  while (!finished()) {
    const auto r = step();
    if (on_step) on_step(r);
  }
}

}  // namespace fdem::fem
