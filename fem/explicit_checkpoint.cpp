#include "fem/explicit_checkpoint.hpp"

#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "fem/explicit_solver.hpp"
#include "fem/material_state_io.hpp"

namespace fdem::fem {

// The private fields of ExplicitSolver that a step depends on (friend of ExplicitSolver).
struct ExplicitCheckpointAccess {
  using Field = std::vector<double> ExplicitSolver::*;
  static constexpr std::pair<const char*, Field> kFields[] = {
      {"u", &ExplicitSolver::u_},
      {"v_half", &ExplicitSolver::vh_},
      {"a", &ExplicitSolver::a_},
      {"du", &ExplicitSolver::du_},
      {"f_int", &ExplicitSolver::fint_},
      {"f_ext", &ExplicitSolver::fext_},
      {"f_damp", &ExplicitSolver::fdamp_},
      {"extra", &ExplicitSolver::extra_},
      {"f_dashpot", &ExplicitSolver::fdash_}};

  static void write(core::H5File& f, const std::string& g, const ExplicitSolver& s) {
    for (const auto& [name, field] : kFields)
      f.write(g + "/" + name, s.*field, {(s.*field).size()});
    f.write(g + "/reactions_old", s.react_old_, {s.react_old_.size()});
    write_material_states(f, g, s.states());  // states(): the fast kernel's brought up to date
    const Energies& e = s.en_;
    const std::vector<double> en = {e.kinetic, e.internal, e.external, e.damping, e.absorbed};
    f.write(g + "/energies", en, {en.size()});
    f.attribute(g, "t", s.t_);
    f.attribute(g, "steps", static_cast<std::int64_t>(s.steps_));
    f.attribute(g, "dt", s.dt_);
    f.attribute(g, "started", static_cast<std::int64_t>(s.started_));
    f.attribute(g, "fast_kernel", static_cast<std::int64_t>(s.kernel_ != nullptr));
  }

  static void read(const core::H5File& f, const std::string& g, ExplicitSolver& s) {
    const std::size_t nd = s.u_.size();
    for (const auto& [name, field] : kFields) s.*field = f.read_doubles_exactly(g + "/" + name, nd);
    s.react_old_ = f.read_doubles_exactly(g + "/reactions_old", s.react_old_.size());
    s.conv_ = read_material_states(f, g, s.conv_.size());
    const auto en = f.read_doubles_exactly(g + "/energies", 5);
    s.en_ = Energies{en[0], en[1], en[2], en[3], en[4]};
    s.t_ = f.read_double_attribute(g, "t");
    s.steps_ = static_cast<long long>(f.read_double_attribute(g, "steps"));
    s.dt_ = f.read_double_attribute(g, "dt");
    s.started_ = f.read_double_attribute(g, "started") != 0.0;
    if (f.read_double_attribute(g, "fast_kernel") != 0.0) {
      s.kernel_ = std::make_unique<ElasticForceKernel>(*s.model_);
      s.states_stale_ = true;
    } else {
      s.kernel_.reset();
      s.states_stale_ = false;
    }
    s.damped_ = s.opt_.rayleigh_alpha > 0 || s.opt_.rayleigh_beta > 0;
  }
};

void write_explicit_state(core::H5File& f, const std::string& group, const ExplicitSolver& s) {
  ExplicitCheckpointAccess::write(f, group, s);
}

StoredExplicitSize stored_explicit_size(const core::H5File& f, const std::string& group) {
  StoredExplicitSize n;
  std::vector<std::uint64_t> dims;
  for (const char* ds : {"/u", "/states"})
    if (!f.exists(group + ds))
      throw InputError(f.path() + ": dataset " + group + ds + " not found");
  f.read_doubles(group + "/u", &dims);
  n.dofs = dims.empty() ? 0 : dims[0];
  f.read_doubles(group + "/states", &dims);
  n.points = dims.empty() ? 0 : dims[0];
  return n;
}

void read_explicit_state(const core::H5File& f, const std::string& group, ExplicitSolver& s) {
  ExplicitCheckpointAccess::read(f, group, s);
}

}  // namespace fdem::fem
