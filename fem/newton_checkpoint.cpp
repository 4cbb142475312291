#include "fem/newton_checkpoint.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/h5_file.hpp"
#include "fem/material_state_io.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::fem {

void write_newton_state(core::H5File& f, const std::string& g, const NewtonSolver& s,
                        long long steps) {
  const NewtonState st = s.state();
  f.write(g + "/u", st.u, {st.u.size()});
  f.write(g + "/f_int", st.f_int, {st.f_int.size()});
  f.write(g + "/du_prev", st.du_prev, {st.du_prev.size()});
  write_material_states(f, g, st.states);
  f.attribute(g, "t", st.t);
  f.attribute(g, "next_dt", st.next_dt);
  f.attribute(g, "dt_prev", st.dt_prev);
  f.attribute(g, "next_dq", s.next_dq());
  f.attribute(g, "dq_prev", s.previous_dq());
  f.attribute(g, "steps", static_cast<std::int64_t>(steps));
}

StoredExplicitSize stored_newton_size(const core::H5File& f, const std::string& g) {
  StoredExplicitSize n;
  std::vector<std::uint64_t> dims;
  for (const char* ds : {"/u", "/states"})
    if (!f.exists(g + ds)) throw InputError(f.path() + ": dataset " + g + ds + " not found");
  f.read_doubles(g + "/u", &dims);
  n.dofs = dims.empty() ? 0 : dims[0];
  f.read_doubles(g + "/states", &dims);
  n.points = dims.empty() ? 0 : dims[0];
  return n;
}

long long read_newton_state(const core::H5File& f, const std::string& g, NewtonSolver& s) {
  const auto nd = static_cast<std::size_t>(s.model().n_dofs());
  NewtonState st;
  st.u = f.read_doubles_exactly(g + "/u", nd);
  st.f_int = f.read_doubles_exactly(g + "/f_int", nd);
  st.du_prev = f.read_doubles_exactly(g + "/du_prev", nd);
  st.states = read_material_states(f, g, s.states().size());
  st.t = f.read_double_attribute(g, "t");
  st.next_dt = f.read_double_attribute(g, "next_dt");
  st.dt_prev = f.read_double_attribute(g, "dt_prev");
  const double steps = f.read_double_attribute(g, "steps");
  if (!(steps >= 0 && steps <= 1e15 && steps == std::floor(steps)))
    throw InputError(f.path() + ": " + g + "@steps = " + core::fmt(steps) + " is not a count");
  s.restore(st);
  s.restore_control(f.read_double_attribute(g, "next_dq"), f.read_double_attribute(g, "dq_prev"));
  return static_cast<long long>(steps);
}

}  // namespace fdem::fem
