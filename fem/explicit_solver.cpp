#include "fem/explicit_solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "fem/lumped_mass.hpp"

namespace fdem::fem {
namespace {
// Energy sums run over fixed blocks of dofs, added in block order: the same bits for any
// number of threads.
constexpr int kBlock = 4096;
}  // namespace

ExplicitSolver::ExplicitSolver(const FeModel& model, const Loads& loads, ExplicitOptions options)
    : model_(&model), loads_(model, loads), opt_(options) {
  dt_crit_ = critical_time_step(model, opt_.rayleigh_alpha, opt_.rayleigh_beta);
  if (opt_.dt <= 0) {
    dt_ = opt_.safety * dt_crit_;
  } else {
    dt_ = opt_.dt;
    if (opt_.check_dt && dt_ > dt_crit_) {
      std::ostringstream s;
      s << "explicit time step dt=" << dt_ << " s exceeds the stable limit " << dt_crit_
        << " s of this mesh and material (2/omega_max from the element eigenvalues"
        << (opt_.rayleigh_alpha > 0 || opt_.rayleigh_beta > 0 ? ", reduced for Rayleigh damping"
                                                              : "")
        << "); use dt <= " << dt_crit_ << " or leave dt out (safety factor " << opt_.safety << ")";
      throw InputError(s.str());
    }
  }
  const int nd = model.n_dofs();
  const auto m = lumped_mass(model);
  mass_.resize(nd);
  inv_mass_.resize(nd);
  mass_free_.resize(nd);
  const auto& fidx = loads_.free_index();
  for (int n = 0; n < model.n_nodes(); ++n)
    for (int k = 0; k < 2; ++k) {
      const int d = 2 * n + k;
      mass_[d] = m[n];
      // Prescribed dofs: zero inverse mass (no acceleration) and no kinetic energy here.
      inv_mass_[d] = fidx[d] >= 0 ? 1.0 / m[n] : 0.0;
      mass_free_[d] = fidx[d] >= 0 ? m[n] : 0.0;
    }
  u_.assign(nd, 0.0);
  vh_ = a_ = du_ = fint_ = fint_old_ = fext_ = fext_old_ = fdamp_ = fdamp_old_ = extra_ = kv_ = u_;
  react_old_.assign(loads_.prescribed_dofs().size(), 0.0);
  conv_.assign(model.n_points(), MaterialState{});
  trial_ = conv_;
  dash_ = lumped_dashpots(model, loads.absorbing);
  fdash_.assign(nd, 0.0);
  const int nb = (nd + kBlock - 1) / kBlock;
  dash_block_.assign(nb + 1, 0);
  for (int b = 0; b <= nb; ++b)  // nodes of block b: 2 n in [b kBlock, (b + 1) kBlock)
    dash_block_[b] = std::lower_bound(dash_.nodes.begin(), dash_.nodes.end(), b * (kBlock / 2)) -
                     dash_.nodes.begin();
}

double ExplicitSolver::dashpot_nodes(std::size_t first, std::size_t last, double h) {
  double work = 0;
  for (std::size_t i = first; i < last; ++i) {
    const int n = dash_.nodes[i], dx = 2 * n, dy = dx + 1;
    const Mat2& C = dash_.c[i];
    const Vec2 vh(vh_[dx], vh_[dy]);
    Vec2 r(fext_[dx] - fint_[dx], fext_[dy] - fint_[dy]);
    if (damped_) r -= Vec2(fdamp_[dx], fdamp_[dy]);
    r -= C * vh;
    const bool free_x = inv_mass_[dx] > 0, free_y = inv_mass_[dy] > 0;
    Vec2 a(0, 0);  // prescribed components keep a = 0
    if (free_x && free_y)
      a = (mass_[dx] * Mat2::Identity() + h * C).inverse() * r;
    else if (free_x)
      a[0] = r[0] / (mass_[dx] + h * C(0, 0));
    else if (free_y)
      a[1] = r[1] / (mass_[dy] + h * C(1, 1));
    a_[dx] = a[0];
    a_[dy] = a[1];
    const Vec2 f = C * (vh + h * a);
    work += du_[dx] * 0.5 * (f[0] + fdash_[dx]) + du_[dy] * 0.5 * (f[1] + fdash_[dy]);
    fdash_[dx] = f[0];
    fdash_[dy] = f[1];
  }
  return work;
}

void ExplicitSolver::set_time_step(double dt) {
  if (started_) throw InputError("the explicit time step can only change before the first step");
  if (!(dt > 0)) throw InputError("explicit time step must be > 0");
  if (opt_.check_dt && dt > dt_crit_) {
    std::ostringstream s;
    s << "explicit time step dt=" << dt << " s exceeds the stable limit " << dt_crit_
      << " s of this mesh and material; use dt <= " << dt_crit_;
    throw InputError(s.str());
  }
  dt_ = dt;
}

void ExplicitSolver::set_velocity(std::span<const double> v) {
  std::copy(v.begin(), v.end(), vh_.begin());
}

void ExplicitSolver::set_displacement(std::span<const double> u) {
  if (started_) throw InputError("the initial displacement can only be set before the first step");
  // Only the linear-elastic kernel works from the total displacement (f = K u); material
  // states would start stress-free whatever u is.
  if (!(opt_.fast_elastic && model_->all_linear_elastic()))
    throw InputError("an initial displacement needs a linear-elastic model (fast_elastic)");
  std::copy(u.begin(), u.end(), u_.begin());
}

void ExplicitSolver::set_initial_state(std::span<const double> u,
                                       std::span<const MaterialState> states) {
  if (started_) throw InputError("the initial state can only be set before the first step");
  if (states.size() != conv_.size())
    throw InputError("initial state: " + std::to_string(states.size()) +
                     " material states for a model of " + std::to_string(conv_.size()) +
                     " Gauss points");
  std::copy(u.begin(), u.end(), u_.begin());
  std::copy(states.begin(), states.end(), conv_.begin());
  trial_ = conv_;
}

void ExplicitSolver::correct_velocity(std::span<const double> dv) {
  for (std::size_t d = 0; d < dv.size(); ++d) {
    if (dv[d] == 0) continue;
    vh_[d] += dv[d];
    du_[d] += dt_ * dv[d];
    u_[d] += dt_ * dv[d];
  }
}

std::vector<double> ExplicitSolver::velocity() const {
  std::vector<double> v(vh_);
  if (!started_) return v;
  for (std::size_t d = 0; d < v.size(); ++d) v[d] += 0.5 * dt_ * a_[d];  // a = 0 if prescribed
  return v;
}

std::span<const MaterialState> ExplicitSolver::states() const {
  if (kernel_ && states_stale_) {
    // Stresses of the total displacement from a stress-free state.
    std::vector<MaterialState> zero(conv_.size());
    std::vector<double> f(u_.size());
    fem::internal_force(*model_, u_, zero, conv_, f, buf_);
    states_stale_ = false;
  }
  return conv_;
}

bool ExplicitSolver::finite() const {
  double s = 0;
  for (std::size_t d = 0; d < u_.size(); ++d) s += u_[d] + vh_[d];
  return std::isfinite(s);
}

void ExplicitSolver::forces(double t) {
  const FeModel& m = *model_;
  const int nd = m.n_dofs();
  fint_old_.swap(fint_);
  fext_old_.swap(fext_);
  fdamp_old_.swap(fdamp_);
  if (kernel_) {
    kernel_->apply(u_, fint_);  // f_int = K u (linear elastic, no states)
    states_stale_ = true;
  } else {
    fem::internal_force(m, du_, conv_, trial_, fint_, buf_);
    conv_.swap(trial_);  // commit (materials' default commit is a copy)
  }
  const double al = opt_.rayleigh_alpha, be = opt_.rayleigh_beta;
  if (be > 0) {
    if (kernel_)
      kernel_->apply(vh_, kv_);
    else
      elastic_force(m, vh_, kv_, buf_);
  }
  damped_ = al > 0 || be > 0;
#pragma omp parallel for schedule(static) if (nd > 8192)
  for (int d = 0; d < nd; ++d) {
    fext_[d] = extra_[d];
    if (damped_) fdamp_[d] = al * mass_[d] * vh_[d] + (be > 0 ? be * kv_[d] : 0.0);
  }
  loads_.add_external_force(t, fext_);  // sparse, serial
}

void ExplicitSolver::advance() {
  const FeModel& m = *model_;
  const int nd = m.n_dofs();
  if (!started_) {
    // Fast kernel only for linear elastic models starting from a stress-free state.
    bool stress_free = true;
    for (const auto& st : conv_)
      stress_free = stress_free && st.stress.isZero(0) && st.strain.isZero(0);
    if (opt_.fast_elastic && m.all_linear_elastic() && stress_free)
      kernel_ = std::make_unique<ElasticForceKernel>(m);
    // a_0 from the initial state (zero strain unless initial states were set).
    for (int d = 0; d < nd; ++d) du_[d] = 0;
    forces(0.0);
    for (int d = 0; d < nd; ++d) a_[d] = (fext_[d] - fint_[d] - fdamp_[d]) * inv_mass_[d];
    dashpot_nodes(0, dash_.nodes.size(), 0.0);  // F_abs = C v_0 (du = 0: no work)
    en_.kinetic = 0;
    for (int d = 0; d < nd; ++d) en_.kinetic += 0.5 * mass_free_[d] * vh_[d] * vh_[d];
  }
  const double h = started_ ? dt_ : 0.5 * dt_;
  // Prescribed dofs have a = 0; their velocity is set below (before u moves).
  const auto& pd = loads_.prescribed_dofs();
  for (std::size_t i = 0; i < pd.size(); ++i) {
    const int d = pd[i];
    vh_[d] = loads_.is_velocity(i) ? loads_.velocity(i, t_ + 0.5 * dt_)
                                   : (loads_.displacement(i, t_ + dt_) - u_[d]) / dt_;
  }
#pragma omp parallel for schedule(static) if (nd > 8192)
  for (int d = 0; d < nd; ++d) {
    vh_[d] += h * a_[d];
    du_[d] = dt_ * vh_[d];
    u_[d] += du_[d];
  }
  t_ += dt_;
  ++steps_;
  started_ = true;
}

void ExplicitSolver::accelerate() {
  const FeModel& m = *model_;
  const int nd = m.n_dofs();
  forces(t_);
  const int nb = (nd + kBlock - 1) / kBlock;
  partial_.resize(5 * static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static) if (nb > 2)
  for (int b = 0; b < nb; ++b) {
    double ke = 0, wi = 0, we = 0, wd = 0;
    const int end = std::min(nd, (b + 1) * kBlock);
    if (damped_) {
      for (int d = b * kBlock; d < end; ++d) {
        wd += du_[d] * 0.5 * (fdamp_[d] + fdamp_old_[d]);
        a_[d] = (fext_[d] - fint_[d] - fdamp_[d]) * inv_mass_[d];
      }
    } else {
      for (int d = b * kBlock; d < end; ++d) a_[d] = (fext_[d] - fint_[d]) * inv_mass_[d];
    }
    const double wa = dashpot_nodes(dash_block_[b], dash_block_[b + 1], 0.5 * dt_);
    for (int d = b * kBlock; d < end; ++d) {
      wi += du_[d] * 0.5 * (fint_[d] + fint_old_[d]);
      we += du_[d] * 0.5 * (fext_[d] + fext_old_[d]);  // all dofs; reactions added below
      const double v = vh_[d] + 0.5 * dt_ * a_[d];
      ke += 0.5 * mass_free_[d] * v * v;
    }
    partial_[5 * b] = ke;
    partial_[5 * b + 1] = wi;
    partial_[5 * b + 2] = we;
    partial_[5 * b + 3] = wd;
    partial_[5 * b + 4] = wa;
  }
  double ke = 0, wi = 0, we = 0, wd = 0, wa = 0;
  for (int b = 0; b < nb; ++b) {
    ke += partial_[5 * b];
    wi += partial_[5 * b + 1];
    we += partial_[5 * b + 2];
    wd += partial_[5 * b + 3];
    wa += partial_[5 * b + 4];
  }
  // Reactions on prescribed dofs: r = F_int + F_damp + F_abs - F_ext (inertia of those
  // nodes left out together with their kinetic energy).
  const auto& pd = loads_.prescribed_dofs();
  for (std::size_t i = 0; i < pd.size(); ++i) {
    const int d = pd[i];
    const double r = fint_[d] + fdamp_[d] + fdash_[d] - fext_[d];
    we += du_[d] * 0.5 * (r + react_old_[i]);
    react_old_[i] = r;
  }
  en_.kinetic = ke;
  en_.internal += wi;
  en_.external += we;
  en_.damping += wd;
  en_.absorbed += wa;
}

}  // namespace fdem::fem
