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
  // A damaged file: a step size that is not a positive number would make the run loop.
  auto value = [&](const char* name, bool positive) {
    const double v = f.read_double_attribute(g, name);
    if (!std::isfinite(v) || (positive ? !(v > 0) : v < 0))
      throw InputError(f.path() + ": " + g + "@" + name + " = " + core::fmt(v) + " is not " +
                       (positive ? "a positive number" : "a number >= 0"));
    return v;
  };
  st.t = value("t", false);
  st.next_dt = value("next_dt", true);
  st.dt_prev = value("dt_prev", false);
  const double steps = f.read_double_attribute(g, "steps");
  if (!(steps >= 0 && steps <= 1e15 && steps == std::floor(steps)))
    throw InputError(f.path() + ": " + g + "@steps = " + core::fmt(steps) + " is not a count");
  const double next_dq = f.read_double_attribute(g, "next_dq"),
               dq_prev = f.read_double_attribute(g, "dq_prev");
  if (!std::isfinite(next_dq) || !std::isfinite(dq_prev))
    throw InputError(f.path() + ": " + g + "@next_dq, dq_prev: not finite numbers");
  s.restore(st);
  s.restore_control(next_dq, dq_prev);
  return static_cast<long long>(steps);
}

}  // namespace fdem::fem
